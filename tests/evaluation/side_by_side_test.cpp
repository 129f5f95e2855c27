// The run.images comparison picture: method | 8 white pixels | ground truth.
#include "evaluation/side_by_side.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(SideBySide, PutsTheImagesNextToEachOtherWithAWhiteGap) {
  const glm::vec3 red(1.f, 0.f, 0.f), blue(0.f, 0.f, 1.f), white(1.f);
  const RgbImage left{2, 1, {red, red}};
  const RgbImage right{1, 2, {blue, blue}};
  const RgbImage out = side_by_side(left, right);
  ASSERT_EQ(out.width, 2 + 8 + 1);
  ASSERT_EQ(out.height, 2);
  ASSERT_EQ(out.pixels.size(), std::size_t(out.width * out.height));
  EXPECT_EQ(out.pixels[0], red);
  EXPECT_EQ(out.pixels[1], red);
  for (int x = 2; x < 10; ++x) EXPECT_EQ(out.pixels[std::size_t(x)], white) << x;
  EXPECT_EQ(out.pixels[10], blue);
  EXPECT_EQ(out.pixels[std::size_t(out.width) + 0], white);  // below the shorter left image
  EXPECT_EQ(out.pixels[std::size_t(out.width) + 10], blue);
}

}  // namespace
}  // namespace oqbench
