// Aila and Laine's while-while kernels in GLSL compute (reference/gl_kernels) on a real GL context
// (llvmpipe here): their layout of the Bvh, their hits against the double-precision ground truth
// for every ray kind and at the extremes, and their work counters against truth's traversal.
#include "reference/gl_kernels/gl_kernels.hpp"
#include "oq/oq_test_support.hpp"
#include "reference/gl_kernels/kernel_bvh.hpp"
#include "reference/truth_caster.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace oqbench::gl_kernels {
namespace {

using oq::test::compare_hits;
using oq::test::compare_occlusion;
using oq::test::grid_camera;

// A debug context (a GL error aborts in the call that made it) and truth's leaf size, so that the
// counters can be held against truth's.
GlKernelOptions options(int leaf = 8, std::string backend = "auto") {
  GlKernelOptions o;
  o.context.backend = std::move(backend);
  o.context.debug = true;
  o.bvh.max_leaf_triangles = leaf;
  return o;
}

struct Variant {
  const char* name;
  Traversal traversal() const {
    return std::string(name) == "gl-while-while" ? Traversal::while_while : Traversal::speculative_while_while;
  }
};
const Variant kVariants[] = {{"gl-while-while"}, {"gl-speculative-while-while"}};

std::unique_ptr<RayCaster> kernel_for(const Scene& scene, const Variant& v, int leaf = 8) {
  auto k = make_gl_kernel(v.name, options(leaf));
  k->build(scene);
  return k;
}

std::unique_ptr<TruthCaster> truth_for(const Scene& scene, int leaf = 8) {
  BvhBuildParams p;
  p.max_leaf_triangles = leaf;
  auto t = std::make_unique<TruthCaster>(p);
  t->build(scene);
  return t;
}

// Primary hits of every variant against truth's: the same triangle for at least `required` of the
// rays (ties at a shared edge counted with `ties`), distances within kMaxTRelErr.
// The largest relative distance error measured on the procedural scenes: 4.1e-7 (the OQ method's
// float tests, which the kernels share; tests/oq/oq_method_test.cpp); the bound is 1.2x that.
constexpr double kMaxTRelErr = 5e-7;
// The any-hit path too, with `light`: shadow rays from truth's primary hits towards it, the same
// occlusion as truth's for every ray.
void expect_primary_agreement(const Scene& scene, const PinholeCamera& cam, double required = 1.0, bool ties = false,
                              std::optional<glm::vec3> light = std::nullopt) {
  auto truth = truth_for(scene);
  const std::vector<Hit> expected = oq::test::primary_hits(*truth, cam);
  RayImage shadows;
  std::vector<std::uint8_t> occ_truth;
  if (light) {
    shadows = make_shadow_rays(scene, expected, cam.width(), cam.height(), cam.origin(), *light);
    occ_truth.resize(shadows.rays.size());
    FrameStats s;
    truth->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ_truth, s);
  }
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    auto k = kernel_for(scene, v);
    const std::vector<Hit> got = oq::test::primary_hits(*k, cam);
    const auto g = compare_hits(got, expected);
    EXPECT_GE(ties ? g.fraction_with_ties() : g.fraction(), required)
        << g.agree << " (+" << g.ties << ") of " << g.rays;
    EXPECT_LE(g.t_rel_max, kMaxTRelErr);
    if (!light) continue;
    std::vector<std::uint8_t> occ(shadows.rays.size());
    FrameStats s;
    k->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ, s);
    EXPECT_EQ(compare_occlusion(shadows, occ, occ_truth).fraction(), 1.0) << "shadow rays";
  }
}

TEST(KernelBvh, LeavesKeepTheBvhsSlotsAndEndWithASentinel) {
  const Scene scene = make_grid_scene(8);
  BvhBuildParams p;
  p.max_leaf_triangles = 4;
  const Bvh bvh = Bvh::build(scene, p);
  const KernelBvh k = KernelBvh::from(bvh, scene);
  EXPECT_EQ(k.nodes.size(), bvh.node_count() - bvh.leaf_count());
  EXPECT_EQ(k.triangles.size(), bvh.triangle_indices().size() + bvh.leaf_count());
  EXPECT_EQ(k.root, 0);
  // Walk every node from the root: each child's box is the Bvh child's, each leaf's records are its
  // triangles in slot order, then the sentinel; every triangle is reached once.
  std::multiset<std::uint32_t> seen;
  std::vector<std::pair<int, int>> todo = {{0, 0}};  // (kernel node, Bvh node)
  while (!todo.empty()) {
    const auto [ki, bi] = todo.back();
    todo.pop_back();
    const KernelNode& n = k.nodes[std::size_t(ki)];
    const BvhNode& b = bvh.node(std::size_t(bi));
    for (int c = 0; c < 2; ++c) {
      const BvhNode& child = bvh.node(std::size_t(c == 0 ? b.left : b.right));
      const int ref = c == 0 ? n.child0 : n.child1;
      EXPECT_EQ(c == 0 ? n.lo0 : n.lo1, child.lo);
      EXPECT_EQ(c == 0 ? n.hi0 : n.hi1, child.hi);
      if (ref >= 0) {
        ASSERT_FALSE(child.leaf());
        todo.push_back({ref, c == 0 ? b.left : b.right});
        continue;
      }
      ASSERT_TRUE(child.leaf());
      std::size_t r = std::size_t(~ref);
      for (std::uint32_t s = child.first; s <= child.last; ++s, ++r) {
        EXPECT_EQ(k.triangles[r].id, bvh.triangle_indices()[s]);
        seen.insert(k.triangles[r].id);
      }
      EXPECT_EQ(k.triangles[r].id, kEndOfLeaf);
    }
  }
  EXPECT_EQ(seen.size(), scene.triangle_count());
  EXPECT_EQ(std::set<std::uint32_t>(seen.begin(), seen.end()).size(), scene.triangle_count());
}

TEST(KernelBvh, ARootLeafAndAnEmptyScene) {
  const Scene one = make_grid_scene(1);
  BvhBuildParams whole;
  whole.max_leaf_triangles = int(one.triangle_count());  // the root is a leaf
  const KernelBvh k = KernelBvh::from(Bvh::build(one, whole), one);
  EXPECT_TRUE(k.nodes.empty());
  EXPECT_EQ(k.root, ~0);
  EXPECT_EQ(k.triangles.size(), one.triangle_count() + 1);
  EXPECT_TRUE(KernelBvh::from(Bvh{}, Scene{}).empty);
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    auto truth = truth_for(one);
    auto kernel = kernel_for(one, v, whole.max_leaf_triangles);
    const PinholeCamera cam = grid_camera(32, 24);
    const auto g = compare_hits(oq::test::primary_hits(*kernel, cam), oq::test::primary_hits(*truth, cam));
    EXPECT_EQ(g.fraction(), 1.0);
    auto empty = make_gl_kernel(v.name, options());
    Scene none;
    empty->build(none);
    for (const Hit& h : oq::test::primary_hits(*empty, cam)) EXPECT_FALSE(h.hit());
  }
}

TEST(GlKernels, NamesAndTheirTraversal) {
  EXPECT_EQ(gl_kernel_names(), (std::vector<std::string>{"gl-while-while", "gl-speculative-while-while"}));
  for (const std::string& n : gl_kernel_names()) EXPECT_EQ(make_gl_kernel(n, options())->name(), n);
  EXPECT_THROW(make_gl_kernel("gl-while", options()), std::invalid_argument);
}

TEST(GlKernels, PrimaryHitsAgreeWithTruth) { expect_primary_agreement(make_grid_scene(8), grid_camera(96, 72)); }

TEST(GlKernels, AxisParallelRaysInABoxRoom) {
  // Odd sizes put exact zero direction components on the centre row and column.
  const Scene scene = make_box_room(4.f);
  for (glm::vec3 fwd : {glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0)}) {
    CameraPose pose;
    pose.forward = fwd;
    pose.up = std::abs(fwd.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    pose.fov_y_deg = 90.f;
    // The room's wall diagonals are hit exactly: either triangle of the shared edge is right.
    // Shadow rays to a light on the room's centre lines run parallel to walls too.
    expect_primary_agreement(scene, PinholeCamera(pose, 63, 47), 1.0, true, glm::vec3(0.f, 1.5f, 0.f));
  }
}

TEST(GlKernels, DegenerateTrianglesNeverHit) {
  const Scene scene = make_random_soup(2000, 11, 0.2f);
  const PinholeCamera cam = oq::test::soup_front_camera(64, 48);
  expect_primary_agreement(scene, cam, 1.0, false, glm::vec3(0.5f, 3.f, 2.f));
  for (const Variant& v : kVariants)
    for (const Hit& h : oq::test::primary_hits(*kernel_for(scene, v), cam))
      if (h.hit()) {
        EXPECT_FALSE(is_degenerate(scene.corner(h.prim, 0), scene.corner(h.prim, 1), scene.corner(h.prim, 2)));
      }
}

TEST(GlKernels, TinyAndHugeScenes) {
  for (float scale : {1e-4f, 1e4f}) {
    SCOPED_TRACE(testing::Message() << "scale " << scale);
    const oq::test::ScaledGrid g = oq::test::scaled_grid(scale);
    expect_primary_agreement(g.scene, PinholeCamera(g.pose, 64, 48), 1.0, false,
                             (glm::vec3(1.5f, 0.45f, 1.2f) + glm::vec3(3.f, -2.f, 5.f)) * scale);
  }
}

// Shadow rays from truth's primary hits (some inactive) and closest hits of rays in every
// direction from inside the grid: the kernels' any-hit and closest-hit paths on uploaded rays.
TEST(GlKernels, ShadowAndArbitraryRaysAgreeWithTruth) {
  const Scene scene = make_grid_scene(8);
  const int w = 80, h = 60;
  const PinholeCamera cam = grid_camera(w, h);
  auto truth = truth_for(scene);
  const std::vector<Hit> primary = oq::test::primary_hits(*truth, cam);
  const RayImage shadows = make_shadow_rays(scene, primary, w, h, cam.origin(), glm::vec3(1.5f, 0.45f, 1.2f));
  RayImage any(w, h);
  oq::test::UnitVectors dirs(7);
  for (std::size_t i = 0; i < any.rays.size(); ++i)
    if (i % 7 != 3) any.rays[i] = Ray{glm::vec3(0.1f, 0.4f, -0.2f), 0.f, dirs.next(), kInfinity};
  std::vector<std::uint8_t> occ_truth(shadows.rays.size()), occ(shadows.rays.size());
  std::vector<Hit> closest_truth(any.rays.size()), closest(any.rays.size());
  FrameStats s;
  truth->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ_truth, s);
  truth->trace_closest(RaySet{RayType::reflection, 1}, any, closest_truth, s);
  std::size_t occluded = 0;
  for (std::uint8_t o : occ_truth) occluded += o;
  ASSERT_GT(occluded, 100u) << "the light should cast shadows";
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    auto k = kernel_for(scene, v);
    k->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ, s);
    EXPECT_EQ(compare_occlusion(shadows, occ, occ_truth).fraction(), 1.0);
    std::fill(closest.begin(), closest.end(), Hit{});
    k->trace_closest(RaySet{RayType::reflection, 1}, any, closest, s);
    EXPECT_EQ(oq::test::active_hit_agreement(any, closest, closest_truth), 1.0);
  }
}

TEST(GlKernels, StatsNameTheirPassesAndClock) {
  const Scene scene = make_grid_scene(4);
  auto k = kernel_for(scene, kVariants[0]);
  std::vector<Hit> hits(32 * 24);
  FrameStats s;
  k->trace_primary(grid_camera(32, 24), hits, s);
  EXPECT_EQ(s.clock,
            static_cast<GlTraversalKernel&>(*k).gl_info().timer_queries_trustworthy ? "timer_query" : "cpu_finish");
  for (const char* p : {"upload", "traverse", "readback"}) EXPECT_TRUE(s.pass_ms.count(p)) << p;
  EXPECT_EQ(s.cast_ms, s.pass_ms["traverse"]);
  EXPECT_GT(s.counters["box_tests"], 0u);
  EXPECT_GT(s.counters["tri_tests"], 0u);
  EXPECT_GT(s.gpu_peak_bytes, 0);
  const auto mem = k->memory_info();
  EXPECT_EQ(mem.at("gpu_total_bytes"), mem.at("gpu_scene_bytes") + mem.at("gpu_rays_bytes"));
  EXPECT_EQ(k->build_info().at("gl_kernel_stack_size"),
            double(static_cast<GlTraversalKernel&>(*k).bvh().max_depth() + 2));
  GlKernelOptions o = options();
  o.count_work = false;
  GlTraversalKernel quiet(o);
  quiet.build(scene);
  FrameStats q;
  quiet.trace_primary(grid_camera(32, 24), hits, q);
  EXPECT_FALSE(q.counters.count("box_tests"));
}

TEST(GlKernels, EglAndOsMesaGiveIdenticalHitsThatAgreeWithTruth) {
  const Scene scene = make_grid_scene(8);
  const PinholeCamera cam = grid_camera(64, 48);
  const std::vector<Hit> expected = oq::test::primary_hits(*truth_for(scene), cam);
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    std::vector<std::vector<Hit>> per_backend;
    for (const char* backend : {"egl", "osmesa"}) {
      std::unique_ptr<RayCaster> k;
      try {
        k = make_gl_kernel(v.name, options(8, backend));
      } catch (const std::exception& e) {
        GTEST_SKIP() << backend << " is not available here: " << e.what();
      }
      k->build(scene);
      per_backend.push_back(oq::test::primary_hits(*k, cam));
    }
    EXPECT_EQ(compare_hits(per_backend[0], per_backend[1]).fraction(), 1.0);
    for (const auto& hits : per_backend) EXPECT_EQ(compare_hits(hits, expected).fraction(), 1.0);
  }
}

}  // namespace
}  // namespace oqbench::gl_kernels
namespace oqbench::gl_kernels {
namespace {

struct Work {
  std::uint64_t box = 0, tri = 0;
};
Work work_of(const FrameStats& s) { return {s.counters.at("box_tests"), s.counters.at("tri_tests")}; }
double rel(std::uint64_t a, std::uint64_t b) { return std::abs(double(a) - double(b)) / double(b); }

// The plain kernel's work against truth's on the same tree (truth's leaf size), primary and shadow
// rays: its order, culling and counting are truth's, so the counts differ only where the float
// tests decide a box or a triangle otherwise than truth's double ones; and every variant's hits
// against truth's (ties at a shared edge or between coplanar triangles counted as agreement).
struct Bounds {
  double box, tri;   // the largest relative difference of the plain kernel's counts from truth's
  double agreement;  // the least agreement of the hits, primary and shadow
};
void expect_work_like_truth(const Scene& scene, const PinholeCamera& cam, const glm::vec3& light, const Bounds& b) {
  auto truth = truth_for(scene);
  FrameStats tp, ts;
  std::vector<Hit> primary(std::size_t(cam.width()) * std::size_t(cam.height())), got(primary.size());
  truth->trace_primary(cam, primary, tp);
  const RayImage shadows = make_shadow_rays(scene, primary, cam.width(), cam.height(), cam.origin(), light);
  std::vector<std::uint8_t> occ_truth(shadows.rays.size()), occ(shadows.rays.size());
  truth->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ_truth, ts);
  Work plain_shadow;
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    FrameStats kp, ks;
    auto k = kernel_for(scene, v);
    k->trace_primary(cam, got, kp);
    k->trace_occluded(RaySet{RayType::shadow, 0}, shadows, occ, ks);
    EXPECT_GE(compare_hits(got, primary).fraction_with_ties(), b.agreement);
    EXPECT_GE(compare_occlusion(shadows, occ, occ_truth).fraction(), b.agreement);
    if (v.traversal() != Traversal::while_while) {
      // Its own order, so its own work; but an any-hit ray culls nothing (its closest hit only
      // changes on the hit that ends it), so it tests the plain kernel's leaves in the plain
      // kernel's order: the same triangles; only its inner traversal may run ahead.
      EXPECT_EQ(work_of(ks).tri, plain_shadow.tri) << "shadow triangle tests";
      EXPECT_GE(work_of(ks).box, plain_shadow.box) << "shadow box tests";
      continue;
    }
    plain_shadow = work_of(ks);
    for (auto [name, t, w] :
         {std::tuple{"primary", work_of(tp), work_of(kp)}, std::tuple{"shadow", work_of(ts), work_of(ks)}}) {
      EXPECT_LE(rel(w.box, t.box), b.box) << name << ": " << w.box << " box tests, truth " << t.box;
      EXPECT_LE(rel(w.tri, t.tri), b.tri) << name << ": " << w.tri << " triangle tests, truth " << t.tri;
    }
  }
}

TEST(GlKernels, WorkEqualsTruthsTraversal) {
  // Measured: equal on the grid; 2.45e-5 of the soup's primary box tests (2 of 81,556), the rest
  // equal. The bound is twice that; the hits all agree.
  const Bounds procedural{5e-5, 5e-5, 1.0};
  expect_work_like_truth(make_grid_scene(8), grid_camera(96, 72), glm::vec3(1.5f, 0.45f, 1.2f), procedural);
  expect_work_like_truth(make_random_soup(2000, 11, 0.2f), oq::test::soup_front_camera(64, 48),
                         glm::vec3(0.5f, 3.f, 2.f), procedural);
}

TEST(GlKernelsSibenik, PrimaryAndShadowRaysAgreeAndWorkEqualsTruths) {
  OQ_REQUIRE_FILE(oq::test::shared_scenes_dir() / "sibenik" / "sibenik.obj");
  const Scene& scene = oq::test::sibenik();
  const PinholeCamera cam = oq::test::sibenik_nave_camera(128, 96);
  // Measured at 128x96: primary rays 1.77% more box tests than truth (711,990 against 699,620) and
  // 0.10% more triangle tests (the float slab test's padding lets more boxes through), shadow rays
  // 4.7e-5 and 2.5e-4; every variant agrees on every ray (with ties). The bounds sit just outside
  // (0.9999: one ray of the 12,288).
  expect_work_like_truth(scene, cam, glm::vec3(0.f, -5.f, 0.f), Bounds{0.02, 0.0015, 0.9999});
}

}  // namespace
}  // namespace oqbench::gl_kernels
