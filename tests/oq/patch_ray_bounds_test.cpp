// PatchRayBounds: the bounds of a patch's rays never cull a box that one of its rays hits (random
// rays, boxes and patches, axis-parallel and grazing rays, camera patches), and they do cull boxes
// that no ray can reach.
#include "renderer/oq/pairing/patch_ray_bounds.hpp"
#include "cpu_pairing_backend.hpp"
#include "oq_test_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace oqbench::oq {
namespace {

Bounds box(glm::vec3 lo, glm::vec3 hi) { return Bounds{lo, hi}; }

bool ray_hits(const Ray& r, const Bounds& b) {
  BvhNode n;
  n.lo = b.lo;
  n.hi = b.hi;
  return test::cpu_box_entry(n, r) < test::CpuPairingBackend::kInf;
}

RayBundle bundle_of(const std::vector<Ray>& rays) {
  RayBundle b;
  for (const Ray& r : rays) b.grow(glm::dvec3(r.org), glm::dvec3(r.dir), r.tnear, r.tfar);
  return b;
}

TEST(PatchRayBounds, OneRay) {
  Ray r;
  r.org = {0.f, 0.f, 0.f};
  r.dir = {0.f, 0.f, -1.f};
  const RayBundle b = bundle_of({r});
  EXPECT_TRUE(b.may_hit(box({-1.f, -1.f, -3.f}, {1.f, 1.f, -2.f})));
  EXPECT_FALSE(b.may_hit(box({-1.f, -1.f, 2.f}, {1.f, 1.f, 3.f})));   // behind the origin
  EXPECT_FALSE(b.may_hit(box({2.f, -1.f, -3.f}, {3.f, 1.f, -2.f})));  // beside the ray
  EXPECT_TRUE(b.may_hit(box({0.f, -1.f, -3.f}, {1.f, 1.f, -2.f})));   // in the box's face plane (axis-parallel)
  EXPECT_TRUE(b.may_hit(box({-1.f, -1.f, -1.f}, {1.f, 1.f, 1.f})));   // origin inside
  Ray s = r;
  s.tfar = 1.5f;
  EXPECT_FALSE(bundle_of({s}).may_hit(box({-1.f, -1.f, -3.f}, {1.f, 1.f, -2.f})));  // ends before the box
  EXPECT_FALSE(RayBundle{}.may_hit(box({-1.f, -1.f, -3.f}, {1.f, 1.f, -2.f})));     // no ray
}

// Conservative: over random bundles of rays (some axis-parallel, some short), every box that one
// ray of the bundle hits is a "may hit"; and most boxes no ray hits are culled.
TEST(PatchRayBounds, NeverCullsABoxARayHits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::size_t hit_boxes = 0, culled_misses = 0, misses = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<Ray> rays;
    const glm::vec3 centre(u(rng), u(rng), u(rng));
    const glm::vec3 heading = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.f, 0.f, -1.5f));
    for (int k = 0; k < 6; ++k) {
      Ray r;
      r.org = centre + 0.05f * glm::vec3(u(rng), u(rng), u(rng));
      r.dir = heading + 0.1f * glm::vec3(u(rng), u(rng), u(rng));
      if (trial % 5 == 0) r.dir = glm::vec3(0.f, 0.f, -1.f);  // axis-parallel
      if (trial % 7 == 0) r.tfar = 0.5f + 2.f * (u(rng) + 1.f);
      rays.push_back(r);
    }
    const RayBundle b = bundle_of(rays);
    const glm::vec3 c(2.f * u(rng), 2.f * u(rng), 2.f * u(rng) - 2.f);
    const glm::vec3 e(0.05f + 0.3f * (u(rng) + 1.f), 0.05f + 0.3f * (u(rng) + 1.f), 0.05f + 0.3f * (u(rng) + 1.f));
    const Bounds bx = box(c - e, c + e);
    bool any = false;
    for (const Ray& r : rays) any = any || ray_hits(r, bx);
    if (any) {
      ++hit_boxes;
      ASSERT_TRUE(b.may_hit(bx)) << "trial " << trial;
    } else {
      ++misses;
      culled_misses += !b.may_hit(bx);
    }
  }
  EXPECT_GT(hit_boxes, 200u);
  EXPECT_GT(double(culled_misses), 0.5 * double(misses));
}

// Camera patches: every pixel ray of a patch that hits a box keeps the pair; random boxes.
TEST(PatchRayBounds, CameraPatchesHoldEveryPixelRay) {
  const int w = 37, h = 23;
  const PinholeCamera cam = test::grid_camera(w, h);
  const ScreenPatchHierarchy sph(w, h, 3);
  const PatchRayBounds bounds = PatchRayBounds::from_camera(sph, cam);
  RayImage image(w, h);
  image.rays = test::CpuPairingBackend::camera_rays(cam);
  const PatchRayBounds from_rays = PatchRayBounds::from_rays(sph, image);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::size_t culled = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const glm::vec3 c = cam.origin() + 3.f * glm::vec3(u(rng), u(rng), u(rng)) + 2.f * cam.forward();
    const Bounds bx = box(c - glm::vec3(0.2f), c + glm::vec3(0.2f));
    for (std::size_t i = 0; i < sph.size(); ++i) {
      const ScreenPatch& p = sph.patch(i);
      if (p.empty()) continue;
      bool any = false;
      for (int y = p.y0; y < p.y1 && !any; ++y)
        for (int x = p.x0; x < p.x1 && !any; ++x) any = ray_hits(image.at(x, y), bx);
      if (any) {
        ASSERT_TRUE(bounds.may_hit(i, bx)) << "patch " << i << " trial " << trial;
        ASSERT_TRUE(from_rays.may_hit(i, bx)) << "patch " << i << " trial " << trial;
      }
      culled += !bounds.may_hit(i, bx);
    }
  }
  EXPECT_GT(culled, 1000u);
}

TEST(PatchRayBounds, InactiveRaysAreLeftOut) {
  const ScreenPatchHierarchy sph(4, 4, 1);
  RayImage image(4, 4);  // every ray inactive
  const PatchRayBounds bounds = PatchRayBounds::from_rays(sph, image);
  for (std::size_t i = 0; i < sph.size(); ++i) EXPECT_TRUE(bounds.bundle(i).empty);
  EXPECT_FALSE(bounds.may_hit(0, box({-1e6f, -1e6f, -1e6f}, {1e6f, 1e6f, 1e6f})));
}

}  // namespace
}  // namespace oqbench::oq
