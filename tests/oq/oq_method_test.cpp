// The OQ method on a real GL context (llvmpipe here): hits agree with the double-precision ground
// truth for every parameter combination, shadows too, and temporal coherence saves queries.
#include "oq_test_support.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <bit>
#include <memory>

namespace oqbench::oq {
namespace {

using test::compare_hits;
using test::grid_camera;

struct Frames {
  std::vector<FrameStats> stats;
};

// The largest relative hit-distance error (|t - t_truth| / t_truth, frames.csv's t_rel_err_max)
// the OQ method's float intersection reaches on the procedural scenes of this file: measured
// 2.4e-7 .. 4.13e-7 (StaticCameraLaterFramesIssueFarFewerQueries), a few float ulps; the bound is
// 1.2x that. A distance computed in lower precision or off by 1e-6 fails it where t_off (1e-4) does not.
constexpr double kMaxTRelErr = 5e-7;

// Traces `frames` primary frames with oq and checks each against truth. Measured: 1.0 in every
// test but ExtremeLeafSizesAndSphDepths (0.99956: one ray of 61x37 on a grid edge, a tie), so the
// default bound allows one ray in 2,000.
Frames expect_primary_agreement(const Scene& scene, const PinholeCamera& cam, const OqParams& params, int frames = 2,
                                double required = 0.9995, bool ties = false) {
  auto truth = test::truth_for(scene);
  const std::size_t n = std::size_t(cam.width()) * std::size_t(cam.height());
  std::vector<Hit> expected(n), got(n);
  FrameStats ts;
  truth->trace_primary(cam, expected, ts);
  std::size_t hits = 0;
  for (const Hit& h : expected) hits += h.hit();
  EXPECT_GE(5 * hits, n) << "the view should see the scene";
  OqMethod oq(params);
  oq.build(scene);
  Frames out;
  for (int f = 0; f < frames; ++f) {
    FrameStats s;
    std::fill(got.begin(), got.end(), Hit{});
    oq.trace_primary(cam, got, s);
    const auto g = compare_hits(got, expected);
    EXPECT_GE(ties ? g.fraction_with_ties() : g.fraction(), required)
        << "frame " << f << ": " << g.agree << " (+" << g.ties << " ties) of " << g.rays;
    EXPECT_LE(g.t_off, n / 1000) << "frame " << f;
    EXPECT_LE(g.t_rel_max, kMaxTRelErr) << "frame " << f;
    EXPECT_GT(s.cast_ms, 0.0);
    out.stats.push_back(s);
  }
  return out;
}

TEST(OqMethod, PrimaryHitsAgreeWithTruthForBothSplitsAndCoherence) {
  const Scene scene = make_grid_scene(8);
  const PinholeCamera cam = grid_camera(64, 48);
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false}) {
      SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " coherence " << coherence);
      OqParams p = test::small_params();
      p.pairing.split = split;
      p.temporal_coherence = coherence;
      expect_primary_agreement(scene, cam, p);
    }
}

TEST(OqMethod, RequeryProbabilityZeroAndOne) {
  const Scene scene = make_grid_scene(8);
  const PinholeCamera cam = grid_camera(64, 48);
  for (double p : {0.0, 1.0}) {
    SCOPED_TRACE(testing::Message() << "requery " << p);
    OqParams params = test::small_params();
    params.pairing.requery_probability = p;
    const Frames f = expect_primary_agreement(scene, cam, params, 3);
    if (p == 0.0) {
      EXPECT_LT(f.stats[2].counters.at("queries"), f.stats[0].counters.at("queries"));
    }
  }
}

TEST(OqMethod, ExtremeLeafSizesAndSphDepths) {
  const Scene scene = make_grid_scene(6);
  const PinholeCamera cam = grid_camera(61, 37);  // odd, non-power-of-two
  OqParams p = test::small_params();
  p.max_leaf_triangles = 1;
  expect_primary_agreement(scene, cam, p);
  p.max_leaf_triangles = 1 << 20;  // one leaf holding the whole scene
  expect_primary_agreement(scene, cam, p);
  p.max_leaf_triangles = 4;
  p.sph_depth = 16;  // deeper than 61x37 allows: single-pixel leaves
  expect_primary_agreement(scene, cam, p);
  p.sph_depth = 0;
  p.min_patch_pixels = 0;
  expect_primary_agreement(scene, cam, p);
  p.sph_depth = 8;
  p.min_patch_pixels = 50;
  expect_primary_agreement(scene, cam, p);
}

TEST(OqMethod, TinyResolutionSmallerThanLeafPatches) {
  const Scene scene = make_grid_scene(4);
  OqParams p = test::small_params();
  p.sph_depth = 5;
  for (glm::ivec2 size : {glm::ivec2(3, 2), glm::ivec2(1, 1), glm::ivec2(5, 1)}) {
    CameraPose pose;
    pose.position = {0.3f, 1.2f, 2.2f};
    pose.forward = glm::vec3(0.13f, 0.f, 0.27f) - pose.position;  // not at a grid vertex
    pose.fov_y_deg = 10.f;
    expect_primary_agreement(scene, PinholeCamera(pose, size.x, size.y), p, 2, 1.0);
  }
}

TEST(OqMethod, AxisParallelRaysInABoxRoom) {
  // Odd sizes put exact zero direction components on the centre row and column.
  const Scene scene = make_box_room(4.f);
  for (glm::vec3 fwd : {glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0)}) {
    CameraPose pose;
    pose.position = {0.f, 0.f, 0.f};
    pose.forward = fwd;
    pose.up = std::abs(fwd.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    pose.fov_y_deg = 90.f;
    // The room's wall diagonals are hit exactly: either triangle of the shared edge is right.
    expect_primary_agreement(scene, PinholeCamera(pose, 63, 47), test::small_params(), 2, 0.9995, true);
  }
}

TEST(OqMethod, DegenerateTrianglesNeverHit) {
  const Scene scene = make_random_soup(2000, 11, 0.2f);
  const PinholeCamera cam = test::soup_front_camera(64, 48);
  expect_primary_agreement(scene, cam, test::small_params());
  OqMethod oq(test::small_params());
  oq.build(scene);
  std::vector<Hit> hits(64 * 48);
  FrameStats s;
  oq.trace_primary(cam, hits, s);
  for (const Hit& h : hits)
    if (h.hit()) {
      EXPECT_FALSE(is_degenerate(scene.corner(h.prim, 0), scene.corner(h.prim, 1), scene.corner(h.prim, 2)));
    }
}

TEST(OqMethod, TinyAndHugeScenes) {
  for (float scale : {1e-4f, 1e4f}) {
    SCOPED_TRACE(testing::Message() << "scale " << scale);
    const test::ScaledGrid g = test::scaled_grid(scale);
    expect_primary_agreement(g.scene, PinholeCamera(g.pose, 64, 48), test::small_params());
  }
}

TEST(OqMethod, StaticCameraLaterFramesIssueFarFewerQueries) {
  const Scene scene = make_grid_scene(12);
  const PinholeCamera cam = grid_camera(96, 72);
  OqParams p = test::test_params();
  p.max_leaf_triangles = 4;
  p.sph_depth = 4;
  const Frames on = expect_primary_agreement(scene, cam, p, 4);
  const double first = double(on.stats[0].counters.at("queries"));
  for (int f = 1; f < 4; ++f) {
    const double later = double(on.stats[std::size_t(f)].counters.at("queries"));
    EXPECT_LT(later, 0.55 * first) << "frame " << f << ": " << later << " vs " << first;
    EXPECT_LT(on.stats[std::size_t(f)].counters.at("box_tests"), on.stats[0].counters.at("box_tests"));
  }
  p.temporal_coherence = false;
  const Frames off = expect_primary_agreement(scene, cam, p, 3);
  EXPECT_EQ(off.stats[1].counters.at("queries"), off.stats[0].counters.at("queries"));
  EXPECT_EQ(off.stats[2].counters.at("queries"), off.stats[0].counters.at("queries"));
}

TEST(OqMethod, StatsNameTheFixedColumns) {
  const Scene scene = make_grid_scene(4);
  OqMethod oq(test::small_params());
  oq.build(scene);
  std::vector<Hit> hits(32 * 24);
  FrameStats s;
  oq.trace_primary(grid_camera(32, 24), hits, s);
  for (const char* k : {"merge", "render_visible", "query", "render_new", "query_wait", "upload", "readback"})
    EXPECT_TRUE(s.pass_ms.contains(k)) << k;
  for (const char* k :
       {"queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "box_tests", "tri_tests"})
    EXPECT_TRUE(s.counters.contains(k)) << k;
  EXPECT_EQ(s.clock, oq.gl_info().timer_queries_trustworthy ? "timer_query" : "cpu_finish");
  EXPECT_NEAR(s.cast_ms,
              s.pass_ms["merge"] + s.pass_ms["render_visible"] + s.pass_ms["query"] + s.pass_ms["render_new"], 1e-9);
  EXPECT_LE(s.counters["queries_visible"], s.counters["queries"]);
  EXPECT_FALSE(oq.description().at("gl_renderer").empty());
  EXPECT_TRUE(oq.gl_info().debug);  // the tests run on debug contexts: GL errors abort
  EXPECT_GT(oq.build_info().at("bvh_nodes"), 0.0);
}

TEST(OqMethod, ShadowRaysAgreeWithTruth) {
  const Scene scene = make_grid_scene(8);
  const int w = 64, h = 48;
  const PinholeCamera cam = grid_camera(w, h);
  auto truth = test::truth_for(scene);
  std::vector<Hit> primary(std::size_t(w) * h);
  FrameStats ts;
  truth->trace_primary(cam, primary, ts);
  const glm::vec3 light(1.5f, 0.45f, 1.2f);
  const RayImage rays = make_shadow_rays(scene, primary, w, h, cam.origin(), light);
  std::vector<std::uint8_t> expected(rays.rays.size()), got(rays.rays.size());
  truth->trace_occluded(RaySet{RayType::shadow, 0}, rays, expected, ts);
  std::size_t occluded = 0;
  for (auto o : expected) occluded += o;
  ASSERT_GT(occluded, rays.active_count() / 20) << "the light should cast shadows";
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false})
      for (double requery : {0.0, 1.0}) {
        SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " coherence " << coherence << " requery "
                                        << requery);
        OqParams p = test::small_params();
        p.pairing.split = split;
        p.temporal_coherence = coherence;
        p.pairing.requery_probability = requery;
        OqMethod oq(p);
        oq.build(scene);
        for (int f = 0; f < 2; ++f) {
          FrameStats s;
          oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, got, s);
          const auto g = test::compare_occlusion(rays, got, expected);
          EXPECT_GE(g.fraction(), 0.9995) << g.agree << " of " << g.rays;  // measured: 1.0
          EXPECT_LE(s.counters["box_tests"] / std::max<std::uint64_t>(1, s.counters["queries"]), std::uint64_t(w * h));
        }
      }
}

TEST(OqMethod, ClosestHitsOfArbitraryRaysAgreeWithTruth) {
  const Scene scene = make_grid_scene(8);
  const int w = 64, h = 48;
  const PinholeCamera cam = grid_camera(w, h);
  auto truth = test::truth_for(scene);
  std::vector<Hit> primary(std::size_t(w) * h);
  FrameStats ts;
  truth->trace_primary(cam, primary, ts);
  // Mirror rays off the floor (unnormalised directions, a finite tfar on some).
  RayImage rays(w, h);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < rays.rays.size(); ++i) {
    if (!primary[i].hit()) continue;
    const glm::vec3 n = glm::normalize(scene.geometric_normal(primary[i].prim));
    const glm::vec3 p = hit_position(scene, primary[i]);
    const glm::vec3 d = cam.direction(int(i) % w, int(i) / w);
    const glm::vec3 nn = glm::dot(n, d) < 0.f ? n : -n;
    Ray r;
    r.org = offset_origin(p, nn, diag);
    r.dir = 3.f * glm::reflect(d, nn);
    r.tfar = (i % 7 == 0) ? 0.2f : kInfinity;
    rays.rays[i] = r;
  }
  std::vector<Hit> expected(rays.rays.size()), got(rays.rays.size());
  truth->trace_closest(RaySet{RayType::reflection, 0}, rays, expected, ts);
  std::size_t hits = 0;
  for (const Hit& hh : expected) hits += hh.hit();
  ASSERT_GT(hits, 100u);
  OqMethod oq(test::small_params());
  oq.build(scene);
  for (int f = 0; f < 2; ++f) {
    FrameStats s;
    oq.trace_closest(RaySet{RayType::reflection, 0}, rays, got, s);
    std::size_t agree = 0, active = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      if (!rays.rays[i].active()) {
        EXPECT_FALSE(got[i].hit());
        continue;
      }
      ++active;
      agree += got[i].prim == expected[i].prim;
    }
    EXPECT_GE(agree + 1, active) << agree << " of " << active;  // measured: all 853
  }
}

TEST(OqMethod, InactiveRaysAreNeverOccluded) {
  const Scene scene = make_grid_scene(4);
  OqMethod oq(test::small_params());
  oq.build(scene);
  RayImage rays(16, 8);  // every ray inactive except one that is blocked by the floor
  Ray r;
  r.org = {0.f, 1.f, 0.f};
  r.dir = {0.f, -2.f, 0.f};
  r.tfar = 1.f;
  rays.rays[5] = r;
  Ray zero = r;
  zero.dir = glm::vec3(0.f);  // a zero direction hits nothing
  rays.rays[6] = zero;
  std::vector<std::uint8_t> occ(rays.rays.size(), 7);
  FrameStats s;
  oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, occ, s);
  for (std::size_t i = 0; i < occ.size(); ++i) EXPECT_EQ(occ[i], i == 5 ? 1 : 0) << i;
  // One castable ray, and only patches holding it are queried or rendered: every query and every
  // rendered pair runs exactly one slab test.
  EXPECT_GT(s.counters["box_tests"], 0u);
  EXPECT_EQ(s.counters["box_tests"], s.counters["queries"] + s.counters["pairs_rendered"]);
  EXPECT_GT(oq.last_counters().pairs_skipped, 0u);
}

TEST(OqMethod, EmptySceneMissesEverything) {
  Scene empty;
  empty.materials.push_back(Material{});
  OqMethod oq(test::small_params());
  oq.build(empty);
  std::vector<Hit> hits(16 * 12, Hit{1.f, 3, 0.f, 0.f});
  FrameStats s;
  oq.trace_primary(grid_camera(16, 12), hits, s);
  for (const Hit& h : hits) EXPECT_FALSE(h.hit());
}

TEST(OqMethod, RenderFrameShadesAndTimesEveryPass) {
  const Scene scene = make_grid_scene(8);
  OqMethod oq(test::small_params());
  oq.build(scene);
  FrameStats s;
  const PinholeCamera cam = grid_camera(64, 48);
  const glm::vec3 light(1.5f, 0.45f, 1.2f);
  const RgbImage img = oq.render_frame(cam, light, s);
  ASSERT_EQ(img.pixels.size(), 64u * 48u);
  for (const char* k :
       {"gbuffer", "shading", "ray_init", "merge", "render_visible", "query", "render_new", "composite"})
    EXPECT_TRUE(s.pass_ms.contains(k)) << k;
  // The frame is truth's direct light with shadows (shade_direct from truth's hits and occlusion).
  auto truth = test::truth_for(scene);
  const test::TruthDirect direct = test::truth_direct(scene, *truth, cam, light);
  // Measured 58.4 dB: the 8-bit frame's quantisation (59 dB alone) and a few edge pixels.
  EXPECT_GE(psnr_db(rmse(img, direct.image(scene, cam, light))), 57.5);
  EXPECT_GT(s.counters["queries"], 0u);
}

TEST(OqMethod, GpuCountersMatchTheCpuCount) {
  const Scene scene = make_grid_scene(8);
  const PinholeCamera cam = grid_camera(64, 48);
  std::vector<Hit> a(64 * 48), b(64 * 48);
  for (auto [rounds, stride] : {std::pair{0, 1}, std::pair{64, 1}, std::pair{0, 2}, std::pair{0, 3}}) {
    SCOPED_TRACE(testing::Message() << "early_out_rounds " << rounds << ", query_stride " << stride);
    OqParams p = test::small_params();
    p.early_out_rounds = rounds;
    p.query_stride = stride;  // the CPU counts the queried rays on the stride's grid
    p.gpu_counters = true;
    OqMethod gpu(p);
    p.gpu_counters = false;
    OqMethod cpu(p);
    gpu.build(scene);
    cpu.build(scene);
    for (int f = 0; f < 2; ++f) {
      FrameStats sg, sc;
      gpu.trace_primary(cam, a, sg);
      cpu.trace_primary(cam, b, sc);
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].prim, b[i].prim);
      EXPECT_EQ(sg.counters["queries"], sc.counters["queries"]);
      // Without the early-out every active fragment of a pair pass runs exactly one slab test;
      // with it, fragments behind the hits so far stop before theirs.
      if (rounds == 0) {
        EXPECT_EQ(sg.counters["box_tests"], sc.counters["box_tests"]);
      } else {
        EXPECT_LT(sg.counters["box_tests"], sc.counters["box_tests"]);
      }
      // The CPU's fragments x triangles bounds what the shaders ran (pixels off the box skip).
      EXPECT_LT(sg.counters["tri_tests"], sc.counters["tri_tests"]);
      EXPECT_GT(sg.counters["tri_tests"], 0u);
    }
  }
}

TEST(OqMethod, EglAndOsMesaGiveIdenticalHits) {
  const Scene scene = make_grid_scene(8);
  const PinholeCamera cam = grid_camera(64, 48);
  std::vector<std::vector<Hit>> results;
  for (const char* backend : {"egl", "osmesa"}) {
    OqParams p = test::small_params();
    p.gl_backend = backend;
    std::unique_ptr<OqMethod> oq;
    try {
      oq = std::make_unique<OqMethod>(p);
    } catch (const std::exception& e) {
      GTEST_SKIP() << backend << " is not available here: " << e.what();
    }
    EXPECT_EQ(oq->gl_info().backend, backend);
    oq->build(scene);
    std::vector<Hit> hits(64 * 48);
    FrameStats s;
    oq->trace_primary(cam, hits, s);
    results.push_back(hits);
  }
  ASSERT_EQ(results.size(), 2u);
  for (std::size_t i = 0; i < results[0].size(); ++i) {
    EXPECT_EQ(results[0][i].prim, results[1][i].prim) << i;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(results[0][i].t), std::bit_cast<std::uint32_t>(results[1][i].t)) << i;
  }
}

}  // namespace
}  // namespace oqbench::oq
