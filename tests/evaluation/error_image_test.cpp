// The error heat map of run.images: wrong rays counted at their pixels over every set of a tree.
#include "evaluation/error_image.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(ErrorImage, CountsWrongRaysAtTheirPixelsAndColoursThem) {
  RayTree tree;
  tree.width = 3;
  tree.height = 1;
  RayTreeSet primary;
  primary.type = RayType::primary;
  primary.camera = true;
  primary.rays = RayImage(3, 1);
  RayTreeSet shadow;
  shadow.type = RayType::shadow;
  shadow.layers = 2;  // two rays per pixel: pixel i holds rays i and i + 3
  shadow.rays = RayImage(3, 2);
  for (Ray& r : shadow.rays.rays) r = Ray{{0, 0, 0}, 0.f, {0, 1, 0}, 1.f};
  shadow.rays.rays[5] = Ray::inactive();
  tree.sets = {primary, shadow};
  RayTreeResults truth, method;
  truth.hits = {{Hit{1.f, 1, 0, 0}, Hit{1.f, 2, 0, 0}, Hit{}}, {}};
  truth.occluded = {{}, {0, 0, 0, 0, 0, 1}};
  method = truth;
  method.hits[0][1] = Hit{2.f, 7, 0, 0};  // pixel 1: another triangle
  method.occluded[1][1] = 1;              // pixel 1: a second wrong ray
  method.occluded[1][3] = 1;              // pixel 0, layer 1
  method.occluded[1][5] = 0;              // inactive: never counted
  EXPECT_EQ(wrong_rays_per_pixel(tree, method, truth), (std::vector<std::uint32_t>{1, 2, 0}));
  RgbImage bg{3, 1, {glm::vec3(1.f), glm::vec3(1.f), glm::vec3(1.f)}};
  const RgbImage heat = error_heat_map({1, 2, 5}, bg);
  EXPECT_EQ(heat.pixels[0], glm::vec3(1.f, 0.f, 0.f));
  EXPECT_EQ(heat.pixels[1], glm::vec3(1.f, 0.5f, 0.f));
  EXPECT_EQ(heat.pixels[2], glm::vec3(1.f, 1.f, 0.f));
  EXPECT_NEAR(error_heat_map({0, 0, 0}, bg).pixels[0].r, 0.3f, 1e-6f);  // no error: truth's image in grey
}

}  // namespace
}  // namespace oqbench
