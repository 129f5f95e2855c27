// Aila and Laine's AO rays (renderer/core/sampled_rays.hpp) cast by truth against analytic
// values: a point on an open plane sees everything (1), at the foot of a wall half of the
// cosine-weighted hemisphere (1/2), inside a closed box nothing (0), and under a ceiling at height
// h within radius r the cone of directions that stay below it, (h / r)^2 of the cosine weight; the
// rays from a camera's primary hits, their inactive pixels and degenerate triangles, and Embree
// on the same rays.
#include "reference_test_support.hpp"
#include "renderer/core/sampled_images.hpp"
#include "renderer/core/sampled_rays.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace oqbench {
namespace {

// 1,024 samples of 128 pixels, each pixel its own rotation: 131,072 rays. (32 samples would do
// for the rotations' half-spaces, but the rotation does not move a sample's angle to the normal,
// so the angles alone are 32 values and an estimate of a cone is off by up to 1/32.)
constexpr int kPixels = 128, kSamples = 1024;

Scene plane_scene(float half) {
  Scene s;
  const std::uint32_t m = add_material(s, Material{});
  add_quad(s, {-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}, {0, 1, 0}, m);
  return s;
}

// The fraction of the AO rays from p (on a surface with normal n) that nothing occludes within
// `radius`: kSamples samples of kPixels pixels, each pixel its own rotation.
double unoccluded(const Scene& scene, const glm::vec3& p, const glm::vec3& n, float radius) {
  auto truth = test::built("truth", scene);
  RayImage rays(kPixels, kSamples);
  const glm::vec3 o = offset_origin(p, n, scene.bounds().diagonal());
  for (int s = 0; s < kSamples; ++s)
    for (int px = 0; px < kPixels; ++px)
      rays.rays[std::size_t(s) * kPixels + std::size_t(px)] =
          Ray{o, 0.f, sampled_direction(n, s, std::uint64_t(px), SampleSpec{}), radius};
  const std::vector<std::uint8_t> occ = test::trace_occluded(*truth, rays);
  std::size_t open = 0;
  for (std::uint8_t v : occ) open += v == 0;
  return double(open) / double(occ.size());
}

TEST(AmbientOcclusion, AnOpenPlaneSeesEverything) {
  EXPECT_EQ(unoccluded(plane_scene(1000.f), {0, 0, 0}, {0, 1, 0}, 10.f), 1.0);
  // Seen from below, the normal flips and the rays leave downwards: still nothing in the way.
  EXPECT_EQ(unoccluded(plane_scene(1000.f), {0, 0, 0}, {0, -1, 0}, 10.f), 1.0);
}

TEST(AmbientOcclusion, AtTheFootOfAWallHalfTheHemisphere) {
  Scene s = plane_scene(1000.f);
  add_quad(s, {0, 0, -1000}, {0, 1000, -1000}, {0, 1000, 1000}, {0, 0, 1000}, {1, 0, 0}, 0);
  // 1 mm from a wall 1 km high and wide: the wall takes the half of the cosine-weighted hemisphere
  // on its side (by symmetry about the wall's plane), less what passes within 1 mm of its foot.
  // Measured: 0.500122 (the rotations' sampling error over 128 pixels); the bound is 4x that.
  EXPECT_NEAR(unoccluded(s, {1e-3f, 0, 0}, {0, 1, 0}, 1e4f), 0.5, 5e-4);
}

TEST(AmbientOcclusion, InsideAClosedBoxNothing) {
  const Scene room = make_box_room(2.f);
  EXPECT_EQ(unoccluded(room, {0, -1, 0}, {0, 1, 0}, 100.f), 0.0);
  EXPECT_EQ(unoccluded(room, {0.3f, 0.2f, 1}, {0, 0, -1}, 100.f), 0.0);  // on a wall, facing in
}

TEST(AmbientOcclusion, UnderACeilingTheRadiusDecides) {
  // A ceiling at h = 10 over planes 200 wide: the origin's offset (1e-5 of the scene's diagonal,
  // 2.8e-3) is 3e-4 of h. (Over planes 2 km wide, h = 1 would be 3% off by the offset alone.)
  Scene s = plane_scene(100.f);
  add_quad(s, {-100, 10, -100}, {100, 10, -100}, {100, 10, 100}, {-100, 10, 100}, {0, -1, 0}, 0);
  // A ray of angle theta from the normal meets the ceiling at h / cos(theta): within r when
  // cos(theta) > h / r, which the cosine weight gives 1 - (h/r)^2 of the rays (cos^2 theta is
  // uniform). Measured: 0.249023 at r = 20 and 0.693359 at r = 12 (expected 0.25 and 0.694444):
  // off by about one sample in 1,024 (1/1024 = 9.8e-4), the 1,024 angles' own steps.
  EXPECT_NEAR(unoccluded(s, {0, 0, 0}, {0, 1, 0}, 20.f), 0.25, 1.5e-3);
  EXPECT_NEAR(unoccluded(s, {0, 0, 0}, {0, 1, 0}, 12.f), 1.0 / 1.44, 1.5e-3);
  EXPECT_EQ(unoccluded(s, {0, 0, 0}, {0, 1, 0}, 9.9f), 1.0);  // short of the ceiling
}

TEST(AmbientOcclusion, GrazingHitsOfAnOpenPlaneSeeEverything) {
  // A camera 1 cm above a plane 200 m wide, looking along it: its lower rows hit the plane at
  // grazing angles down to 0.01 / 100 rad. Every AO and diffuse ray of those hits leaves upwards
  // from an origin offset off the plane, so none may find the plane again.
  const Scene s = plane_scene(100.f);
  CameraPose pose;
  pose.position = {0.f, 0.01f, 0.f};
  pose.forward = {0.f, 0.f, -1.f};
  pose.fov_y_deg = 10.f;
  const PinholeCamera cam(pose, 64, 48);
  auto truth = test::built("truth", s);
  const std::vector<Hit> hits = test::trace_primary(*truth, cam);
  std::size_t active = 0;
  for (int sample = 0; sample < 32; ++sample) {
    const RayImage ao = make_sampled_rays(s, hits, 64, 48, cam.origin(), sample, SampleSpec{}, 5.f);
    const RayImage diffuse = make_sampled_rays(s, hits, 64, 48, cam.origin(), sample, SampleSpec{}, kInfinity);
    const auto occ = test::trace_occluded(*truth, ao);
    const auto hit = test::trace_closest(*truth, diffuse);
    for (std::size_t i = 0; i < occ.size(); ++i) {
      if (!ao.rays[i].active()) continue;
      ++active;
      ASSERT_EQ(occ[i], 0) << "pixel " << i << " sample " << sample;
      ASSERT_FALSE(hit[i].hit()) << "pixel " << i << " sample " << sample;
    }
  }
  EXPECT_GT(active, 32u * 64u * 20u);  // the lower rows (the horizon is the middle row)
}

TEST(AmbientOcclusion, RaysFromPrimaryHitsAreTheSameForEveryMethodAndSkipMissesAndDegenerates) {
  const Scene soup = make_random_soup(3000, 5, 0.2f);  // a fifth of the triangles degenerate
  const PinholeCamera cam(soup_camera_pose(), 96, 72);
  auto truth = test::built("truth", soup);
  auto embree = test::built("embree-packet16", soup);
  const std::vector<Hit> hits = test::trace_primary(*truth, cam);
  std::size_t misses = 0, degenerate = 0, active = 0;
  for (int sample : {0, 7, 31}) {
    const RayImage a = make_sampled_rays(soup, hits, 96, 72, cam.origin(), sample, SampleSpec{}, 0.3f);
    const RayImage b = make_sampled_rays(soup, hits, 96, 72, cam.origin(), sample, SampleSpec{}, 0.3f);
    ASSERT_EQ(a.rays.size(), b.rays.size());
    for (std::size_t i = 0; i < a.rays.size(); ++i) {
      ASSERT_EQ(std::memcmp(&a.rays[i], &b.rays[i], sizeof(Ray)), 0) << i;  // a pure function
      const Hit& h = hits[i];
      const bool degen = h.hit() && !(glm::length(soup.geometric_normal(h.prim)) > 0.f);
      if (!h.hit() || degen) {
        EXPECT_FALSE(a.rays[i].active()) << i;
        (h.hit() ? degenerate : misses) += 1;
        continue;
      }
      ++active;
      glm::vec3 n = glm::normalize(soup.geometric_normal(h.prim));
      const glm::vec3 p = hit_position(soup, h);
      if (glm::dot(n, cam.origin() - p) < 0.f) n = -n;
      EXPECT_GT(glm::dot(a.rays[i].dir, n), 0.f) << i;      // leaves on the viewer's side
      EXPECT_GT(glm::dot(a.rays[i].org - p, n), 0.f) << i;  // from an origin offset to it
      EXPECT_EQ(a.rays[i].tfar, 0.3f);
    }
    // Embree answers the same rays as truth (agreement measured: 1.0 at each sample).
    const auto t = test::trace_occluded(*truth, a), e = test::trace_occluded(*embree, a);
    std::size_t same = 0;
    for (std::size_t i = 0; i < t.size(); ++i) same += t[i] == e[i];
    EXPECT_GE(double(same) / double(t.size()), 0.999) << "sample " << sample;
  }
  EXPECT_GT(misses, 0u);
  EXPECT_GT(active, 1000u);
  (void)degenerate;  // a degenerate triangle is never hit by truth (its test rejects zero area)
}

// The AO image of the arcade hall's view from `samples` samples a pixel, cast by `caster`.
RgbImage hall_ao(RayCaster& caster, const Scene& hall, const std::vector<Hit>& hits, const PinholeCamera& cam,
                 int samples, float radius, const SampleSpec& spec = {}) {
  std::vector<RayImage> rays;
  std::vector<std::vector<std::uint8_t>> occ;
  for (int s = 0; s < samples; ++s) {
    rays.push_back(make_sampled_rays(hall, hits, cam.width(), cam.height(), cam.origin(), s, spec, radius));
    occ.push_back(test::trace_occluded(caster, rays.back()));
  }
  return ao_image(rays, occ);
}

double rmse_of(const RgbImage& a, const RgbImage& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    sum += double(a.pixels[i].x - b.pixels[i].x) * (a.pixels[i].x - b.pixels[i].x);
  return std::sqrt(sum / double(a.pixels.size()));
}

TEST(AmbientOcclusion, FewerSamplesConvergeToTruthsManySampleImage) {
  // The speed/accuracy setting: the AO image from N samples against truth's 256-sample image of
  // the same view (the converged reference), at 48x36. Measured RMSE: 0.1667 (4 samples), 0.0663
  // (16), 0.0216 (64), falling about as N^-0.8 (Halton points with rotations; random ones would
  // fall as N^-0.5). At 64x48 against 1,024 samples: 0.164, 0.068, 0.0228, 0.0073 (256).
  const Scene hall = make_arcade_hall();
  const PinholeCamera cam(hall_camera_pose(), 48, 36);
  auto truth = test::built("truth", hall);
  const std::vector<Hit> hits = test::trace_primary(*truth, cam);
  const float radius = 0.25f * hall.bounds().diagonal();
  const RgbImage reference = hall_ao(*truth, hall, hits, cam, 256, radius);
  const double e4 = rmse_of(hall_ao(*truth, hall, hits, cam, 4, radius), reference);
  const double e16 = rmse_of(hall_ao(*truth, hall, hits, cam, 16, radius), reference);
  const double e64 = rmse_of(hall_ao(*truth, hall, hits, cam, 64, radius), reference);
  EXPECT_NEAR(e4, 0.1667, 0.02);
  EXPECT_NEAR(e16, 0.0663, 0.008);
  EXPECT_NEAR(e64, 0.0216, 0.003);
  // Without the per-pixel rotation every pixel takes the same directions: an error of about the
  // same size (measured 0.1528, 0.0687, 0.0249), but the same in neighbouring pixels (structured
  // noise, which an RMSE does not see), and a different image of the same rays' expectation.
  const SampleSpec fixed{1, false};
  EXPECT_NEAR(rmse_of(hall_ao(*truth, hall, hits, cam, 4, radius, fixed), reference), 0.1528, 0.02);
  EXPECT_NEAR(rmse_of(hall_ao(*truth, hall, hits, cam, 64, radius, fixed), reference), 0.0249, 0.003);
  // Every pixel is a fraction; the view has open and occluded parts.
  double lo = 1.0, hi = 0.0;
  for (const glm::vec3& p : reference.pixels) lo = std::min(lo, double(p.x)), hi = std::max(hi, double(p.x));
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(lo, 0.6);
  EXPECT_GT(hi, 0.9);
}

TEST(AmbientOcclusion, ImagesOfNoRayAreOpenForAoAndEmptyForDiffuse) {
  RayImage none(3, 2);  // every ray inactive
  const std::vector<RayImage> rays = {none, none};
  const RgbImage ao = ao_image(rays, std::vector<std::vector<std::uint8_t>>(2, std::vector<std::uint8_t>(6, 1)));
  const RgbImage diffuse = diffuse_hit_image(rays, std::vector<std::vector<Hit>>(2, std::vector<Hit>(6)));
  for (const glm::vec3& p : ao.pixels) EXPECT_EQ(p, glm::vec3(1.f));
  for (const glm::vec3& p : diffuse.pixels) EXPECT_EQ(p, glm::vec3(0.f));
  EXPECT_THROW((void)ao_image(rays, std::vector<std::vector<std::uint8_t>>(1)), std::invalid_argument);
}

}  // namespace
}  // namespace oqbench
