// The four steps of the pairing against a CPU test double of the GL passes: the hits found through
// the pairing are exactly those of brute force, for every parameter combination, and temporal
// coherence saves queries.
#include "renderer/oq/pairing/pairing.hpp"
#include "cpu_pairing_backend.hpp"
#include "oq_test_support.hpp"
#include "renderer/oq/pairing/live_patch_mask.hpp"
#include "renderer/oq/pairing/patch_ray_bounds.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::CpuPairingBackend;
using test::grid_camera;

struct Case {
  int leaf = 4;
  int sph_depth = 3;
  SplitCriterion split = SplitCriterion::RelativeArea;
  bool coherence = true;
  double requery = 0.1;
  int batch = 8;
  bool cull = false;    // PatchRayBounds of the rays (Pairing::set_patch_bounds)
  bool demote = false;  // demote_leaves_without_hits after every frame
  int merge_hold = 32;  // PairingOptions::max_merge_hold (0: the thesis's merge)
  int wave = 0;         // PairingOptions::query_wave (0: the thesis's step 3)
  bool eye = false;     // the backend orders waves by the eye's distance (camera rays)
};

// Runs `frames` frames and checks each against brute force.
void expect_exact(const Scene& scene, const std::vector<Ray>& rays, int w, int h, const Case& c, bool any_hit,
                  int frames = 3) {
  BvhBuildParams bp;
  bp.max_leaf_triangles = c.leaf;
  const Bvh bvh = Bvh::build(scene, bp);
  ScreenPatchHierarchy sph(w, h, c.sph_depth);
  PairingOptions o;
  o.split = c.split;
  o.requery_probability = c.requery;
  o.query_batch = c.batch;
  o.max_merge_hold = c.merge_hold;
  o.query_wave = c.wave;
  Pairing pairing(bvh.nodes(), sph, o);
  CpuPairingBackend backend(scene, bvh, sph, any_hit);
  if (c.eye) backend.set_eye(glm::dvec3(rays.front().org));
  const std::vector<std::int32_t> leaves = bvh.leaf_of_triangle();
  RayImage image(w, h);
  image.rays = rays;
  const PatchRayBounds bounds = PatchRayBounds::from_rays(sph, image);
  if (c.cull) pairing.set_patch_bounds(&bounds);
  std::vector<std::uint32_t> prims;
  std::vector<double> ts;
  test::brute_force(scene, rays, any_hit, prims, ts);
  std::size_t hits = 0;
  for (auto p : prims) hits += p != kNoHit;
  ASSERT_GT(hits, rays.size() / (any_hit ? 20 : 10)) << "the view should see the scene";
  for (int f = 0; f < frames; ++f) {
    backend.set_rays(rays);
    pairing.run_frame(backend, c.coherence);
    std::size_t same = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (any_hit) {
        ASSERT_EQ(backend.prims()[i] != kNoHit, prims[i] != kNoHit) << "frame " << f << " pixel " << i;
        continue;
      }
      ASSERT_EQ(backend.best_t()[i], ts[i]) << "frame " << f << " pixel " << i;
      same += backend.prims()[i] == prims[i];
    }
    if (!any_hit) {
      EXPECT_GE(double(same), 0.999 * double(rays.size()));  // ties at shared edges
    }
    if (c.demote) pairing.demote_leaves_without_hits(backend.prims(), leaves);
    const PairingCounters& k = pairing.counters();
    EXPECT_LE(k.queries_visible, k.queries);
    if (c.demote && f == 0 && !any_hit) {
      EXPECT_GT(k.leaves_demoted, 0u);
    }
    if (!c.cull) {
      EXPECT_EQ(k.pairs_culled, 0u);
    }
  }
}

TEST(Pairing, ExactClosestHitsForEveryParameterCombination) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false})
      for (double requery : {0.0, 1.0, 0.3}) {
        SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " coherence " << coherence << " requery "
                                        << requery);
        expect_exact(scene, rays, w, h, Case{4, 3, split, coherence, requery, 8}, false);
      }
}

// Culling pairs whose box no ray of the patch can reach keeps every hit exact, for camera rays and
// shadow-like rays, with and without temporal coherence.
TEST(Pairing, CullingByRayBoundsKeepsHitsExact) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false}) {
      SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " coherence " << coherence);
      expect_exact(scene, rays, w, h, Case{4, 3, split, coherence, 0.1, 8, true}, false);
    }
  expect_exact(scene, rays, w, h, Case{1, 16, SplitCriterion::RelativeArea, true, 1.0, 1, true}, false);
}

// And saves queries: the same frames with culling issue fewer queries, the difference found on the
// CPU (pairs_culled), and the same pairs are rendered from the second frame on.
TEST(Pairing, CullingSavesQueries) {
  const int w = 64, h = 48;
  const Scene scene = make_grid_scene(8);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{});
  ScreenPatchHierarchy sph(w, h, 4);
  RayImage image(w, h);
  image.rays = rays;
  const PatchRayBounds bounds = PatchRayBounds::from_rays(sph, image);
  std::uint64_t queries[2] = {0, 0}, culled[2] = {0, 0};
  for (int cull = 0; cull < 2; ++cull) {
    Pairing pairing(bvh.nodes(), sph, PairingOptions{});
    if (cull) pairing.set_patch_bounds(&bounds);
    CpuPairingBackend backend(scene, bvh, sph, false);
    for (int f = 0; f < 3; ++f) {
      backend.set_rays(rays);
      pairing.run_frame(backend, true);
      queries[cull] += pairing.counters().queries;
      culled[cull] += pairing.counters().pairs_culled;
    }
  }
  EXPECT_EQ(culled[0], 0u);
  EXPECT_GT(culled[1], 0u);
  EXPECT_LT(queries[1], queries[0]);
}

// Demoting visible leaves without a hit of their own after every frame keeps every later frame
// exact (the demoted leaves are queried again), with the merge hysteresis on and off.
TEST(Pairing, DemotingLeavesWithoutHitsKeepsHitsExact) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (int hold : {0, 32}) {
      SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " merge hold " << hold);
      Case c{4, 3, split, true, 0.1, 8, true, true, hold};
      expect_exact(scene, rays, w, h, c, false, 6);
      c.cull = false;
      expect_exact(scene, rays, w, h, c, false, 6);
    }
}

// Step 3 in waves, nearest first, rendering each wave's visible leaves before the next: every
// hit stays exact, closest and any hit, with the other levers on and off, the smallest waves too.
TEST(Pairing, QueryWavesKeepHitsExact) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (int wave : {1, 7, 64})
      for (bool levers : {false, true}) {
        SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " wave " << wave << " levers " << levers);
        Case c{4, 3, split, true, 0.1, 8, levers, levers, levers ? 32 : 0, wave, true};
        expect_exact(scene, rays, w, h, c, false, 4);
        c.eye = false;  // queue order
        expect_exact(scene, rays, w, h, c, false, 2);
      }
}

// The first frame meets the hits of the nearest leaves: fewer pairs are visible, so fewer are
// split and queried, and the smaller QPH is queried less in later frames too.
TEST(Pairing, QueryWavesSaveQueriesInTheFirstFrame) {
  const int w = 64, h = 48;
  const Scene scene = make_random_soup(3000, 5, 0.f);  // deep: most triangles lie behind others
  CameraPose pose;
  pose.position = {0.5f, 0.5f, 2.4f};
  pose.forward = {0.f, 0.f, -1.f};
  pose.fov_y_deg = 45.f;
  const auto rays = CpuPairingBackend::camera_rays(PinholeCamera(pose, w, h));
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{4});
  ScreenPatchHierarchy sph(w, h, 4);
  std::uint64_t first[2] = {0, 0}, later[2] = {0, 0};
  for (int waves = 0; waves < 2; ++waves) {
    PairingOptions o;
    o.query_wave = waves ? 16 : 0;
    Pairing pairing(bvh.nodes(), sph, o);
    CpuPairingBackend backend(scene, bvh, sph, false);
    backend.set_eye(glm::dvec3(rays.front().org));
    for (int f = 0; f < 4; ++f) {
      backend.set_rays(rays);
      pairing.run_frame(backend, true);
      (f == 0 ? first : later)[waves] += pairing.counters().queries;
    }
  }
  // Measured: 10,705 against 35,715 first-frame queries (0.30), 15,469 against 45,596 later (0.34).
  EXPECT_LT(first[1] * 10, first[0] * 4) << first[1] << " vs " << first[0];
  EXPECT_LT(later[1] * 100, later[0] * 45) << later[1] << " vs " << later[0];
}

TEST(Pairing, ExtremeLeafSizesAndSphDepths) {
  const int w = 33, h = 21;  // odd sizes
  const Scene scene = make_grid_scene(5);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  expect_exact(scene, rays, w, h, Case{1, 3}, false);
  expect_exact(scene, rays, w, h, Case{1 << 20, 3}, false);  // one leaf for the whole scene
  expect_exact(scene, rays, w, h, Case{4, 16}, false);       // deeper than the resolution allows
  expect_exact(scene, rays, w, h, Case{4, 0}, false);        // the SPH is one patch
  expect_exact(scene, rays, w, h, Case{4, 3, SplitCriterion::FirstSph, true, 0.1, 1}, false);  // batch 1
}

TEST(Pairing, ExactAnyHitWithInactiveRays) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const PinholeCamera cam = grid_camera(w, h);
  // Shadow-like rays: from the floor points towards a light, every third ray inactive.
  std::vector<Ray> rays;
  const glm::vec3 light(1.5f, 0.45f, 1.2f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec3 d = cam.direction(x, y);
      const float t = d.y < 0.f ? -cam.origin().y / d.y : -1.f;
      if (t < 0.f || (x + y) % 3 == 0) {
        rays.push_back(Ray::inactive());
        continue;
      }
      Ray r;
      r.org = cam.origin() + t * d + glm::vec3(0.f, 1e-4f, 0.f);
      r.dir = light - r.org;
      r.tfar = 1.f - 1e-4f;
      rays.push_back(r);
    }
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false}) {
      expect_exact(scene, rays, w, h, Case{4, 3, split, coherence, 0.1, 16}, true);
      expect_exact(scene, rays, w, h, Case{4, 3, split, coherence, 0.1, 16, true}, true);
    }
}

TEST(Pairing, TemporalCoherenceIssuesFewerQueriesInLaterFrames) {
  const int w = 64, h = 48;
  const Scene scene = make_grid_scene(8);
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{4});
  ScreenPatchHierarchy sph(w, h, 4);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (bool coherence : {true, false}) {
    PairingOptions o;
    o.requery_probability = 0.1;
    Pairing pairing(bvh.nodes(), sph, o);
    CpuPairingBackend backend(scene, bvh, sph, false);
    std::vector<std::uint64_t> queries;
    for (int f = 0; f < 4; ++f) {
      backend.set_rays(rays);
      pairing.run_frame(backend, coherence);
      queries.push_back(pairing.counters().queries);
    }
    if (coherence) {
      // Frame 0 queries every pair it creates; later frames only the invisible leaves (here about
      // 70% of the leaves), the re-queried visible ones and what merging and splitting changed.
      for (int f = 1; f < 4; ++f) EXPECT_LT(double(queries[f]), 0.55 * double(queries[0])) << "frame " << f;
      // A static view: the second frame renders what the first found, in step 2.
      EXPECT_EQ(pairing.counters().pairs_rendered_new, 0u);
    } else {
      for (int f = 1; f < 4; ++f) EXPECT_EQ(queries[f], queries[0]);
    }
  }
}

TEST(Pairing, MergesPairsThatBecameInvisible) {
  const int w = 32, h = 24;
  const Scene scene = make_grid_scene(4);
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{2});
  ScreenPatchHierarchy sph(w, h, 3);
  // Re-query every visible leaf, so that stale visibility is noticed at once.
  Pairing pairing(bvh.nodes(), sph, PairingOptions{SplitCriterion::RelativeArea, 1.0, 8, 1});
  CpuPairingBackend backend(scene, bvh, sph, false);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  backend.set_rays(rays);
  pairing.run_frame(backend, true);
  const std::size_t full = pairing.qph().pair_count();
  ASSERT_GT(full, 10u);
  EXPECT_EQ(pairing.counters().merges, 0u);
  // Every ray now points away from the scene: the next frame's queries find every leaf invisible,
  // and step 1 of the frame after merges the whole hierarchy back into the root pair.
  std::vector<Ray> away = rays;
  for (Ray& r : away) r.dir = -r.dir;
  backend.set_rays(away);
  pairing.run_frame(backend, true);
  EXPECT_EQ(pairing.counters().queries_visible, 0u);
  backend.set_rays(away);
  pairing.run_frame(backend, true);
  EXPECT_EQ(pairing.qph().pair_count(), 1u) << "from " << full;
  EXPECT_GT(pairing.counters().merges, 0u);
  EXPECT_EQ(pairing.counters().queries, 1u);  // only the root is left to query
  for (auto p : backend.prims()) EXPECT_EQ(p, kNoHit);
}

TEST(Pairing, DeterministicForASeed) {
  const int w = 32, h = 24;
  const Scene scene = make_random_soup(300, 7);
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{4});
  ScreenPatchHierarchy sph(w, h, 3);
  CameraPose pose;
  pose.position = {0.5f, 0.5f, 2.5f};
  pose.forward = {0.f, 0.f, -1.f};
  const auto rays = CpuPairingBackend::camera_rays(PinholeCamera(pose, w, h));
  auto run = [&](std::uint64_t seed) {
    Pairing p(bvh.nodes(), sph, PairingOptions{SplitCriterion::RelativeArea, 0.5, 8, seed});
    CpuPairingBackend b(scene, bvh, sph, false);
    std::vector<std::uint64_t> q;
    for (int f = 0; f < 4; ++f) {
      b.set_rays(rays);
      p.run_frame(b, true);
      q.push_back(p.counters().requeries);
    }
    return q;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(Pairing, PatchesWithoutLiveRaysAreNeitherQueriedNorRendered) {
  const int w = 40, h = 30;
  const Scene scene = make_grid_scene(6);
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{4});
  ScreenPatchHierarchy sph(w, h, 3);
  const std::vector<Ray> all = CpuPairingBackend::camera_rays(grid_camera(w, h));
  // Live: the left third and a few scattered pixels; the rest inactive.
  RayImage part(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + std::size_t(x);
      if (x < w / 3 || i % 97 == 0) part.rays[i] = all[i];
    }
  RayImage full(w, h);
  full.rays = all;
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph}) {
    SCOPED_TRACE(split_criterion_name(split));
    Pairing pairing(bvh.nodes(), sph, PairingOptions{split, 0.3, 8, 1});
    CpuPairingBackend backend(scene, bvh, sph, false);
    // Frames: partly live, all live (the QPH grows into what was skipped), partly live again.
    for (const RayImage* rays : {&part, &full, &part}) {
      ActivePixelTable active;
      active.set_from_rays(*rays);
      pairing.set_live_patches(live_patch_mask(sph, active));
      backend.set_rays(rays->rays);
      backend.queried_patches.clear();
      backend.rendered_patches.clear();
      pairing.run_frame(backend, true);
      for (std::int32_t p : backend.queried_patches) EXPECT_GT(active.count(sph.patch(std::size_t(p))), 0u) << p;
      for (std::int32_t p : backend.rendered_patches) EXPECT_GT(active.count(sph.patch(std::size_t(p))), 0u) << p;
      EXPECT_EQ(pairing.counters().pairs_skipped > 0, rays == &part);
      std::vector<std::uint32_t> prims;
      std::vector<double> ts;
      test::brute_force(scene, rays->rays, false, prims, ts);
      std::size_t same = 0;
      for (std::size_t i = 0; i < prims.size(); ++i) {
        ASSERT_EQ(backend.best_t()[i], ts[i]) << i;
        same += backend.prims()[i] == prims[i];
      }
      EXPECT_GE(double(same), 0.999 * double(prims.size()));
    }
  }
  ScreenPatchHierarchy small(8, 8, 2);
  Pairing p(bvh.nodes(), small, PairingOptions{});
  EXPECT_THROW(p.set_live_patches(std::vector<std::uint8_t>(3, 1)), std::invalid_argument);
}

TEST(Pairing, LivePatchMasks) {
  ScreenPatchHierarchy sph(9, 7, 2);
  RayImage rays(9, 7);
  rays.rays[std::size_t(6) * 9 + 8] = Ray{};  // the bottom-right pixel only
  ActivePixelTable active;
  active.set_from_rays(rays);
  const std::vector<std::uint8_t> live = live_patch_mask(sph, active);
  ASSERT_EQ(live.size(), sph.size());
  // Exactly the path from the root to the leaf holding (8, 6).
  for (std::size_t i = 0; i < sph.size(); ++i) EXPECT_EQ(live[i] != 0, sph.patch(i).contains(8, 6)) << i;
  EXPECT_EQ(live_patch_count(sph, live), 3u);
  // Leaves only, then propagated: the same mask.
  std::vector<std::uint8_t> leaves(sph.size(), 0);
  for (std::uint32_t l : sph.leaves()) leaves[l] = live[l];
  propagate_live_leaves(sph, leaves);
  EXPECT_EQ(leaves, live);
  active.set_all_active(9, 7);
  EXPECT_TRUE(live_patch_mask(sph, active).empty());
  EXPECT_EQ(live_patch_count(sph, {}), live_patch_count(sph, std::vector<std::uint8_t>(sph.size(), 1)));
}

TEST(Pairing, EmptyBvhDoesNothing) {
  ScreenPatchHierarchy sph(8, 8, 2);
  Pairing pairing({}, sph, PairingOptions{});
  Scene empty;
  Bvh bvh;
  CpuPairingBackend backend(empty, bvh, sph, false);
  pairing.run_frame(backend, true);
  EXPECT_EQ(pairing.counters().queries, 0u);
  EXPECT_EQ(pairing.counters().pairs_rendered, 0u);
}

TEST(Pairing, RejectsBadOptions) {
  ScreenPatchHierarchy sph(8, 8, 2);
  EXPECT_THROW(Pairing({}, sph, PairingOptions{SplitCriterion::RelativeArea, 1.5, 8, 1}), std::invalid_argument);
  EXPECT_THROW(Pairing({}, sph, PairingOptions{SplitCriterion::RelativeArea, 0.1, 0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace oqbench::oq

namespace oqbench::oq {
namespace {

// The visible QPH leaves after a frame (what step 3 of the next frame may re-query).
std::size_t visible_leaves(const Pairing& p) {
  std::size_t n = 0;
  for (std::int32_t id : p.qph().leaves()) n += p.qph().pair(id).visible ? 1 : 0;
  return n;
}

// The `requeries` counter on a static view: none in the first frame (nothing is visible yet),
// none with probability 0, every visible leaf with probability 1, and about p of them otherwise.
TEST(Pairing, RequeriesCountTheVisibleLeavesQueriedAgain) {
  const int w = 64, h = 48;
  const Scene scene = make_grid_scene(8);
  const Bvh bvh = Bvh::build(scene, BvhBuildParams{4});
  ScreenPatchHierarchy sph(w, h, 4);
  const auto rays = CpuPairingBackend::camera_rays(grid_camera(w, h));
  for (double p : {0.0, 1.0, 0.3}) {
    SCOPED_TRACE(testing::Message() << "requery probability " << p);
    PairingOptions o;
    o.requery_probability = p;
    Pairing pairing(bvh.nodes(), sph, o);
    CpuPairingBackend backend(scene, bvh, sph, false);
    backend.set_rays(rays);
    pairing.run_frame(backend, true);
    EXPECT_EQ(pairing.counters().requeries, 0u);
    std::uint64_t requeried = 0, candidates = 0;
    for (int f = 1; f < 6; ++f) {
      const std::size_t visible = visible_leaves(pairing);
      ASSERT_GT(visible, 20u);
      backend.set_rays(rays);
      pairing.run_frame(backend, true);
      const std::uint64_t r = pairing.counters().requeries;
      EXPECT_LE(r, pairing.counters().queries);  // part of `queries`
      if (p == 0.0) {
        EXPECT_EQ(r, 0u) << "frame " << f;
      }
      if (p == 1.0) {
        EXPECT_EQ(r, visible) << "frame " << f;
      }
      requeried += r;
      candidates += visible;
    }
    if (p > 0.0 && p < 1.0) {  // binomial: within 4 standard deviations
      const double n = double(candidates), sd = std::sqrt(n * p * (1.0 - p));
      EXPECT_NEAR(double(requeried), n * p, 4.0 * sd) << requeried << " of " << candidates;
    }
  }
}

}  // namespace
}  // namespace oqbench::oq
