// The printed scene summary.
#include "renderer/scene/scene_summary.hpp"

#include "renderer/scene/default_room.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(SceneSummary, GroupsThousands) {
  EXPECT_EQ(group_thousands(0), "0");
  EXPECT_EQ(group_thousands(999), "999");
  EXPECT_EQ(group_thousands(1000), "1,000");
  EXPECT_EQ(group_thousands(331179), "331,179");
  EXPECT_EQ(group_thousands(1234567), "1,234,567");
}

TEST(SceneSummary, NamesCountsBoundsMaterialKindsAndWarnings) {
  Scene s = make_random_soup(2000, 1, 0.25f);
  s.warnings.push_back("x.obj:3: something odd");
  const std::string text = scene_summary(s, s.stats());
  EXPECT_NE(text.find("scene random-soup (builtin:random-soup)"), std::string::npos) << text;
  EXPECT_NE(text.find("triangles 2,000 (500 degenerate)"), std::string::npos) << text;
  EXPECT_NE(text.find("normals per face"), std::string::npos) << text;
  EXPECT_NE(text.find("materials 2: 0 transparent, 0 mirror"), std::string::npos) << text;
  EXPECT_NE(text.find("  warning: x.obj:3: something odd\n"), std::string::npos) << text;

  const Scene room = make_default_room({2000});
  const std::string r = scene_summary(room, room.stats());
  EXPECT_NE(r.find("materials 9: 1 transparent, 1 mirror, 0 emissive"), std::string::npos) << r;
  EXPECT_NE(r.find("bounds (-5, 0, -5) .. (5, 5, 5)"), std::string::npos) << r;
}

}  // namespace
}  // namespace oqbench
