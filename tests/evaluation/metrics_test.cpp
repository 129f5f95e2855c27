#include "evaluation/metrics.hpp"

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

TEST(Metrics, HitErrorsSayWhatWentWrong) {
  RayImage rays(5, 1);
  for (int i = 0; i < 4; ++i) rays.rays[std::size_t(i)] = Ray{{0, 0, 0}, 0.f, {1, 0, 0}, kInfinity};
  std::vector<Hit> got(5), truth(5);
  got[0] = Hit{2.0f, 1, 0.f, 0.f};  // right triangle, 1% too far
  truth[0] = Hit{1.98f, 1, 0.f, 0.f};
  got[1] = Hit{4.0f, 2, 0.f, 0.f};  // another triangle, 4.0 vs 5.0: wrong, t error 20%
  truth[1] = Hit{5.0f, 3, 0.f, 0.f};
  got[2] = Hit{3.0f, 4, 0.f, 0.f};  // a hit where truth misses: wrong, no t error
  got[4] = Hit{1.0f, 9, 0.f, 0.f};  // inactive ray: not counted
  const HitErrors e = hit_errors(got, truth, rays, false);
  EXPECT_EQ(e.wrong_hits, 2u);
  EXPECT_EQ(e.both_hit, 2u);
  EXPECT_NEAR(e.t_rel_err_max, 0.2, 1e-6);
  EXPECT_NEAR(e.t_rel_err_mean, (0.02 / 1.98 + 0.2) / 2.0, 1e-6);
  // Camera rays: every ray counts, the inactive-looking last one too.
  EXPECT_EQ(hit_errors(got, truth, rays, true).wrong_hits, 3u);
  // A tie at the same distance is not wrong.
  std::vector<Hit> tie{Hit{2.f, 5, 0.f, 0.f}}, ref{Hit{2.f, 6, 0.f, 0.f}};
  EXPECT_EQ(hit_errors(tie, ref, RayImage(1, 1), true).wrong_hits, 0u);
  EXPECT_EQ(hit_errors({}, {}, RayImage(0, 0), true).t_rel_err_mean, 0.0);
}

TEST(Metrics, ShadowErrorsSplitAcneFromLeaks) {
  RayImage rays(5, 1);
  for (int i = 0; i < 4; ++i) rays.rays[std::size_t(i)] = Ray{{0, 0, 0}, 0.f, {1, 0, 0}, 1.f};
  const std::vector<std::uint8_t> got{1, 0, 1, 0, 1}, truth{0, 1, 1, 0, 0};
  const ShadowErrors e = shadow_errors(rays, got, truth);
  EXPECT_DOUBLE_EQ(e.false_occlusion, 0.25);  // ray 0: shadowed, lit in truth (ray 4 inactive)
  EXPECT_DOUBLE_EQ(e.false_light, 0.25);      // ray 1: lit, occluded in truth
  const ShadowErrors none = shadow_errors(RayImage(5, 1), got, truth);
  EXPECT_EQ(none.false_occlusion, 0.0);
  EXPECT_EQ(none.false_light, 0.0);
}

TEST(Metrics, LitErrorsAgainstAFullResolutionReference) {
  // Cast at 2 x 1, the reference at 4 x 2: each reference pixel takes the cast pixel over it.
  const std::vector<std::uint8_t> lit{1, 0};
  const std::vector<std::uint8_t> ref_lit{1, 1, 1, 0,  //
                                          0, 0, 0, 0};
  std::vector<Hit> ref_primary(8, Hit{1.f, 0, 0.f, 0.f});
  ref_primary[4] = Hit{};  // no surface: not counted
  const ShadowErrors e = lit_errors(lit, 2, 1, ref_lit, ref_primary, 4, 2);
  EXPECT_DOUBLE_EQ(e.false_occlusion, 1.0 / 7.0);  // pixel 2: lit in the reference, the cast pixel 1 is not
  EXPECT_DOUBLE_EQ(e.false_light, 1.0 / 7.0);      // pixel 5: shadowed in the reference, cast pixel 0 lit
  EXPECT_THROW(lit_errors(lit, 2, 2, ref_lit, ref_primary, 4, 2), std::logic_error);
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
