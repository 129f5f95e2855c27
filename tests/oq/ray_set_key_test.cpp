#include "renderer/oq/ray_set.hpp"

#include <gtest/gtest.h>

#include <set>

namespace oqbench::oq {
namespace {

TEST(RaySetKey, TheFramePathsSetsAreNotTheCallersOfTheSameTypeAndBounce) {
  EXPECT_NE(RaySetKey::frame_shadows(0), RaySetKey::cast(RaySet{RayType::shadow, 0}, true));
  EXPECT_NE(RaySetKey::frame_reflections(1), RaySetKey::cast(RaySet{RayType::reflection, 1}, false));
  EXPECT_TRUE(RaySetKey::frame_shadows(2).any_hit);
  EXPECT_FALSE(RaySetKey::frame_reflections(2).any_hit);
  EXPECT_EQ(RaySetKey::camera().source, RaySource::Camera);
  EXPECT_EQ(RaySetKey::cast(RaySet{RayType::refraction, 3}, false).source, RaySource::Textures);
  // Closest and any hit of one RaySet are two sets.
  EXPECT_NE(RaySetKey::cast(RaySet{RayType::reflection, 2}, false),
            RaySetKey::cast(RaySet{RayType::reflection, 2}, true));
}

TEST(RaySetKey, NamesAndOrder) {
  EXPECT_EQ(ray_set_name(RaySetKey::camera()), "primary");
  EXPECT_EQ(ray_set_name(RaySetKey::cast(RaySet{RayType::refraction, 1}, false)), "refraction");
  EXPECT_EQ(ray_set_name(RaySetKey::cast(RaySet{RayType::shadow, 0}, true)), "shadow");
  EXPECT_EQ(ray_set_name(RaySetKey::frame_shadows(1)), "frame:shadow");
  EXPECT_EQ(ray_set_name(RaySetKey::frame_reflections(0)), "frame:reflection");
  // The caller's sets first, by ray type, then the frame path's.
  const std::set<RaySetKey> keys = {RaySetKey::frame_reflections(0), RaySetKey::cast(RaySet{RayType::shadow, 0}, true),
                                    RaySetKey::frame_shadows(0), RaySetKey::camera()};
  std::vector<std::string> names;
  for (const RaySetKey& k : keys) names.push_back(ray_set_name(k));
  EXPECT_EQ(names, (std::vector<std::string>{"primary", "shadow", "frame:shadow", "frame:reflection"}));
}

}  // namespace
}  // namespace oqbench::oq
