#include "bench/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace oqbench {
namespace {

TEST(Metrics, HitAgreementCountsTriangleAndMiss) {
  std::vector<Hit> a(4), b(4);
  a[0].prim = 1;
  b[0].prim = 1;  // same triangle
  a[1].prim = 2;
  b[1].prim = 3;                               // different triangle
  a[2].prim = 5;                               // hit vs miss
  EXPECT_DOUBLE_EQ(hit_agreement(a, b), 0.5);  // pixel 3: both miss
}

TEST(Metrics, ShadowAgreementOnlyOverActiveRays) {
  RayImage rays(2, 2);
  rays.rays[0] = Ray{{0, 0, 0}, 0.f, {1, 0, 0}, 1.f};
  rays.rays[1] = Ray{{0, 0, 0}, 0.f, {1, 0, 0}, 1.f};
  std::vector<std::uint8_t> a{1, 0, 1, 1}, b{1, 1, 0, 0};
  EXPECT_DOUBLE_EQ(shadow_agreement(rays, a, b), 0.5);
  RayImage none(2, 2);
  EXPECT_DOUBLE_EQ(shadow_agreement(none, a, b), 1.0);
}

TEST(Metrics, RmseAndPsnr) {
  RgbImage a{1, 2, {glm::vec3(0.f), glm::vec3(1.f)}};
  RgbImage b{1, 2, {glm::vec3(0.f), glm::vec3(0.f)}};
  EXPECT_NEAR(rmse(a, b), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(psnr_db(0.1), 20.0, 1e-9);
  EXPECT_TRUE(std::isinf(psnr_db(rmse(a, a))));
}

}  // namespace
}  // namespace oqbench

namespace oqbench {
namespace {
TEST(Metrics, TiesAtTheSameDistanceAgreeButNotAsTriangles) {
  std::vector<Hit> a(3), b(3);
  a[0] = Hit{2.0f, 7, 0.1f, 0.1f};
  b[0] = Hit{2.0f + 1e-6f, 9, 0.2f, 0.2f};  // coplanar duplicate: a tie
  a[1] = Hit{2.0f, 7, 0.f, 0.f};
  b[1] = Hit{2.1f, 9, 0.f, 0.f};  // a different surface
  a[2] = Hit{3.0f, 4, 0.f, 0.f};  // hit vs miss
  EXPECT_NEAR(hit_agreement(a, b), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(triangle_agreement(a, b), 0.0, 1e-12);
}
}  // namespace
}  // namespace oqbench
