// The OQ method's approximate settings (OqParams: visibility_threshold, query_stride,
// invisible_requery_interval, robust_numerics): at their exact defaults nothing moves (the counters
// gate, results/ci/counters.csv, holds them bit for bit); at an approximate value, on a scene built
// so that the approximation must fail, the error metrics (evaluation/metrics.hpp) report the loss.
#include "evaluation/frame_accuracy.hpp"
#include "evaluation/metrics.hpp"
#include "oq_test_support.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "secondary_ray_builders.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

void add_quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, std::uint32_t material) {
  const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
  for (const glm::vec3& p : {a, b, c, a, c, d}) {
    s.positions.push_back(p);
    s.normals.push_back(n);
  }
  s.material_ids.push_back(material);
  s.material_ids.push_back(material);
}

// A wall at z = -2 facing the camera at the origin (looking down -z), and in front of it at
// z = -1 a quad `w` x `h` wide centred at (cx, cy).
Scene wall_and_quad(float cx, float cy, float w, float h) {
  Scene s;
  s.name = "wall-and-quad";
  s.materials.resize(2);
  add_quad(s, {-4, -4, -2}, {4, -4, -2}, {4, 4, -2}, {-4, 4, -2}, 0);
  add_quad(s, {cx - w / 2, cy - h / 2, -1}, {cx + w / 2, cy - h / 2, -1}, {cx + w / 2, cy + h / 2, -1},
           {cx - w / 2, cy + h / 2, -1}, 1);
  return s;
}

PinholeCamera front_camera(int w, int h) {
  CameraPose pose;
  pose.position = {0.f, 0.f, 0.f};
  pose.forward = {0.f, 0.f, -1.f};
  pose.fov_y_deg = 60.f;
  return PinholeCamera(pose, w, h);
}

// Small pairs, so that the quad is a BVH leaf and patches are a few pixels.
OqParams fine_params() {
  OqParams p = test::small_params();
  p.max_leaf_triangles = 2;
  p.sph_depth = 5;
  p.pairing.requery_probability = 0.0;
  return p;
}

HitErrors primary_errors(OqMethod& oq, RayCaster& truth, const PinholeCamera& cam) {
  const std::vector<Hit> got = test::primary_hits(oq, cam);
  return hit_errors(got, test::primary_hits(truth, cam), RayImage(cam.width(), cam.height()), true);
}

// The first frame's wrong primary hits of the OQ method with `p` (fine_params at SPH depth 2,
// patches of 16 x 12 pixels) on `scene`.
std::uint64_t first_frame_wrong_hits(const Scene& scene, OqParams p, RayCaster& truth, const PinholeCamera& cam) {
  p.sph_depth = 2;
  OqMethod oq(p);
  oq.build(scene);
  return primary_errors(oq, truth, cam).wrong_hits;
}

// Pixels whose truth hit is the quad of wall_and_quad.
std::size_t quad_pixels(const Scene& scene, RayCaster& truth, const PinholeCamera& cam) {
  std::size_t n = 0;
  for (const Hit& h : test::primary_hits(truth, cam)) n += h.hit() && scene.material_ids[h.prim] == 1;
  return n;
}

// The quad covers 4 pixels: a threshold of 8 samples makes every query of its pairs invisible, so
// its rays see the wall behind. (Patches of at most 8 pixels would be lost whatever they show:
// the patches here are 16 x 12.)
TEST(OqApproximations, VisibilityThresholdLosesTrianglesSmallerThanIt) {
  const PinholeCamera cam = front_camera(64, 48);
  // 2 x 2 pixels at the image centre: a pixel is 2 tan(30 deg) / 48 = 0.024 units at z = -1.
  const float px = 2.f * std::tan(glm::radians(30.f)) / 48.f;
  const Scene scene = wall_and_quad(0.5f * px, 0.5f * px, 1.9f * px, 1.9f * px);
  auto truth = test::truth_for(scene);
  const std::size_t on_quad = quad_pixels(scene, *truth, cam);
  ASSERT_GE(on_quad, 1u);
  ASSERT_LE(on_quad, 8u);
  for (std::uint64_t threshold : {0u, 8u}) {
    OqParams p = fine_params();
    p.pairing.visibility_threshold = threshold;
    EXPECT_EQ(first_frame_wrong_hits(scene, p, *truth, cam), threshold == 0 ? 0u : on_quad) << threshold;
  }
}

// A quad one pixel wide on an odd column: with stride 2 no queried ray meets its box (patches
// start at even columns, 16 x 12 at SPH depth 2), so its pairs stay invisible and its rays see
// the wall.
TEST(OqApproximations, QueryStrideLosesWhatFallsBetweenTheQueriedRays) {
  const PinholeCamera cam = front_camera(64, 48);
  const float px = 2.f * std::tan(glm::radians(30.f)) / 48.f;
  // Column 33 (odd): its centre is at x = (33 + 0.5 - 32) px = 1.5 px; rows 20..27.
  const Scene scene = wall_and_quad(1.5f * px, 0.f, 0.5f * px, 8.f * px);
  auto truth = test::truth_for(scene);
  const std::size_t on_quad = quad_pixels(scene, *truth, cam);
  ASSERT_GE(on_quad, 6u);
  for (int stride : {1, 2}) {
    OqParams p = fine_params();
    p.query_stride = stride;
    EXPECT_EQ(first_frame_wrong_hits(scene, p, *truth, cam), stride == 1 ? 0u : on_quad) << stride;
  }
}

// The camera turns towards a quad that was off screen: with re-queries every 4 frames most of the
// leaves over it are not asked again in the next frame, so it is missing there.
TEST(OqApproximations, InvisibleRequeryIntervalMissesWhatComesIntoView) {
  const Scene scene = wall_and_quad(0.9f, 0.f, 0.3f, 0.6f);
  auto truth = test::truth_for(scene);
  const PinholeCamera before = front_camera(64, 48);
  CameraPose turned = before.pose();
  turned.forward = glm::normalize(glm::vec3(0.45f, 0.f, -1.f));
  const PinholeCamera after(turned, 64, 48);
  for (int interval : {1, 4}) {
    OqParams p = fine_params();
    p.pairing.invisible_requery_interval = interval;
    OqMethod oq(p);
    oq.build(scene);
    EXPECT_EQ(primary_errors(oq, *truth, before).wrong_hits, 0u);  // first frame: all queried
    const HitErrors e = primary_errors(oq, *truth, after);
    if (interval == 1) {
      EXPECT_EQ(e.wrong_hits, 0u);
    } else {
      // Measured 156 of 3,072: the quad's pixels whose leaves wait for their turn.
      EXPECT_GE(e.wrong_hits, 140u) << "interval " << interval;
      EXPECT_GT(oq.last_counters().queries_deferred, 0u);
    }
    // Frames later every leaf has had its turn: exact again.
    for (int f = 0; f < interval; ++f) primary_errors(oq, *truth, after);
    EXPECT_EQ(primary_errors(oq, *truth, after).wrong_hits, 0u) << "interval " << interval;
  }
}

// Rays that run exactly in the face planes of the floating box of the box room (direction
// components exactly 0, origins on the planes): the robust slab test handles the zero components,
// the plain one computes 0 * inf and loses boxes.
TEST(OqApproximations, PlainNumericsMissRaysInsideBoxFaces) {
  const Scene scene = make_box_room(4.f);
  Bounds box;
  for (std::size_t t = scene.triangle_count() - 12; t < scene.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) box.grow(scene.corner(t, k));
  std::vector<Ray> list;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.f, -1.f})
      for (int b_side = 0; b_side < 2; ++b_side)
        for (float fc : {0.f, 0.25f, 0.5f, 0.75f, 1.f}) {
          const int b = (a + 1) % 3, c = (a + 2) % 3;
          Ray r;
          r.org[a] = s > 0.f ? -1.9f : 1.9f;
          r.org[b] = b_side ? box.hi[b] : box.lo[b];
          r.org[c] = box.lo[c] + fc * (box.hi[c] - box.lo[c]);
          r.dir = glm::vec3(0.f);
          r.dir[a] = s;
          r.tnear = 0.f;
          r.tfar = kInfinity;
          list.push_back(r);
        }
  RayImage rays(int(list.size()), 1);
  rays.rays = list;
  auto truth = test::truth_for(scene);
  const std::vector<Hit> expected = test::closest(*truth, rays);
  for (bool robust : {true, false}) {
    OqParams p = test::small_params();
    p.robust_numerics = robust;
    OqMethod oq(p);
    oq.build(scene);
    const HitErrors e = hit_errors(test::closest(oq, rays), expected, rays, false);
    if (robust)
      EXPECT_EQ(e.wrong_hits, 0u);
    else
      EXPECT_GE(e.wrong_hits, 47u) << "of " << rays.rays.size();  // measured 52 of 60
  }
}

// A green quad `gap` in front of a red wall 2 units away (near 0.01, far 100): the frame against
// truth's direct light by the frame rows' own metrics (psnr_db, frame_shadow_agreement_exact) and
// the quad's pixels the wall shows through.
struct ShallowDepth {
  double red_on_quad = 0.0, psnr_db = 0.0, shadow_agreement_exact = 0.0;
};

ShallowDepth shallow_depth(float gap, FrameDepth depth) {
  Scene scene = wall_and_quad(0.f, 0.f, 1.2f, 1.2f);
  for (glm::vec3& p : scene.positions)
    if (p.z == -1.f) p.z = -2.f + gap;
  scene.materials[0].kd = {0.8f, 0.f, 0.f};
  scene.materials[1].kd = {0.f, 0.8f, 0.f};
  CameraPose pose = front_camera(64, 48).pose();
  pose.near = 0.01f;
  pose.far = 100.f;
  const PinholeCamera cam(pose, 64, 48);
  const glm::vec3 light(0.f, 0.f, 0.5f);
  auto truth = test::truth_for(scene);
  const test::TruthDirect direct = test::truth_direct(scene, *truth, cam, light);
  const std::vector<Hit>& h = direct.primary;
  OqParams p = test::small_params();
  p.frame_depth = depth;
  OqMethod oq(p);
  oq.build(scene);
  FrameStats s;
  const RgbImage img = oq.render_frame(cam, light, s);
  std::size_t quad = 0, red = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!h[i].hit() || scene.material_ids[h[i].prim] != 1) continue;
    ++quad;
    red += img.pixels[i].r > img.pixels[i].g;
  }
  EXPECT_GT(quad, h.size() / 8);
  ShallowDepth d;
  d.red_on_quad = double(red) / double(quad);
  d.psnr_db = psnr_db(rmse(img, direct.image(scene, cam, light)));
  d.shadow_agreement_exact = frame_shadow_agreement(oq, *truth, lit_pixels(direct.shadows, direct.occluded), h).exact;
  return d;
}

// The 32-bit float depth with reversed Z (the exact default, `auto`) keeps the quad at both gaps.
// A 16-bit depth (a step of about 6 mm at 2 units) loses it at 1 mm, a 24-bit one (about 24 um)
// at 2 um: the wall shows on every pixel of the quad. Measured: 63.16 dB and agreement 1 where the
// quad is kept; 13.25 dB and lit agreement 0.8125 (the wall's light differs) with depth16 at 1 mm,
// 10.28 dB with depth24 at 2 um.
TEST(OqApproximations, ShallowFrameDepthLetsTheSurfaceBehindThrough) {
  for (FrameDepth exact : {FrameDepth::Auto, FrameDepth::Depth32F})
    for (float gap : {1e-3f, 2e-6f}) {
      const ShallowDepth d = shallow_depth(gap, exact);
      EXPECT_EQ(d.red_on_quad, 0.0) << gap;
      EXPECT_GE(d.psnr_db, 62.0) << gap;
      EXPECT_EQ(d.shadow_agreement_exact, 1.0) << gap;
    }
  const ShallowDepth d24_mm = shallow_depth(1e-3f, FrameDepth::Depth24);
  EXPECT_EQ(d24_mm.red_on_quad, 0.0);
  EXPECT_GE(d24_mm.psnr_db, 62.0);
  const ShallowDepth d24 = shallow_depth(2e-6f, FrameDepth::Depth24);
  EXPECT_GE(d24.red_on_quad, 0.9);
  EXPECT_LE(d24.psnr_db, 12.0);
  const ShallowDepth d16 = shallow_depth(1e-3f, FrameDepth::Depth16);
  EXPECT_GE(d16.red_on_quad, 0.9);
  EXPECT_LE(d16.psnr_db, 15.0);
  EXPECT_LE(d16.shadow_agreement_exact, 0.85);
}

// ---- what each approximate setting saves, and what it costs, on the default room -------------
// The room with a 2,000-triangle knot at 128x96, three frames of primary and shadow rays (truth's
// hits give the shadow rays), the default [oq] but one setting: every figure below is an exact,
// deterministic count (the gate's default-room-approximate case holds them combined).

struct SetCast {
  PairingCounters counters;
  std::uint64_t query_box_tests = 0;
};

struct RoomCast {
  std::vector<SetCast> primary, shadow;  // per frame
  HitErrors hits;                        // the last frame's primary rays against truth
  ShadowErrors shadows;                  // and its shadow rays
};

SetCast last_cast(const OqMethod& oq, const RaySetKey& key) {
  for (const RaySetInfo& i : oq.ray_sets())
    if (i.key == key) return {i.last, i.query_box_tests};
  ADD_FAILURE() << "no ray set " << ray_set_name(key);
  return {};
}

RoomCast cast_room(const OqParams& params) {
  static const Scene room = make_default_room({.object_triangles = 2000});
  const PinholeCamera cam(default_room_camera(), 128, 96);
  auto truth = test::truth_for(room);
  const test::TruthDirect direct = test::truth_direct(room, *truth, cam, default_room_light());
  const std::vector<Hit>& expected = direct.primary;
  const RayImage& shadow_rays = direct.shadows;
  std::vector<std::uint8_t> occ(shadow_rays.rays.size());
  OqMethod oq(params);
  oq.build(room);
  RoomCast r;
  for (int f = 0; f < 3; ++f) {
    std::vector<Hit> got(expected.size());
    FrameStats s;
    oq.trace_primary(cam, got, s);
    r.primary.push_back(last_cast(oq, RaySetKey::camera()));
    r.hits = hit_errors(got, expected, RayImage(128, 96), true);
    oq.trace_occluded(RaySet{RayType::shadow, 0}, shadow_rays, occ, s);
    r.shadow.push_back(last_cast(oq, RaySetKey::cast(RaySet{RayType::shadow, 0}, true)));
    r.shadows = shadow_errors(shadow_rays, occ, direct.occluded);
  }
  return r;
}

OqParams room_params() {
  OqParams p = test::small_params();
  p.max_leaf_triangles = 16;  // the [oq] defaults the gate's room case runs
  p.sph_depth = 4;
  return p;
}

double fragments_per_query(const SetCast& c) {
  return double(c.query_box_tests) / double(std::max<std::uint64_t>(1, c.counters.queries));
}

// Within 10% of a measured count or fraction: a setting ignored (no loss, no saving) or a loss
// that grew fails, a last-bit change of another Mesa build does not.
void expect_about(double got, double measured, const char* what) {
  EXPECT_NEAR(got, measured, 0.1 * measured) << what << " (measured " << measured << ")";
}

TEST(OqApproximationSavings, ExactDefaultsAreExact) {
  const RoomCast exact = cast_room(room_params());
  EXPECT_EQ(exact.hits.wrong_hits, 0u);
  EXPECT_LE(exact.hits.t_rel_err_max, 2e-6);  // measured 1.43e-6
  EXPECT_EQ(exact.shadows.false_light, 0.0);
  EXPECT_EQ(exact.shadows.false_occlusion, 0.0);
}

// query_stride k: a query tests the rays on a k-grid of its patch, about 1/k^2 of them (a little
// more: a patch of 8 x 6 pixels keeps ceil(8/k) x ceil(6/k)). Measured per query against the
// exact run's, first frame: k = 2 primary 0.264, shadow 0.281; k = 4 0.0836, 0.0917.
TEST(OqApproximationSavings, QueryStrideTestsAboutOneInKSquaredOfTheQueriedRays) {
  OqParams base = room_params();
  base.gpu_counters = false;  // the CPU's count of the query pass's box tests (query_box_tests)
  // Whole patches on both sides: a stride keeps the whole patch (its grid starts at the patch's
  // first pixel), so the exact side without the footprint lever is what the stride thins.
  base.clip_footprint = false;
  const RoomCast exact = cast_room(base);
  for (int k : {2, 4}) {
    SCOPED_TRACE(testing::Message() << "query_stride " << k);
    OqParams p = base;
    p.query_stride = k;
    const RoomCast r = cast_room(p);
    const double kk = double(k * k);
    for (double ratio : {fragments_per_query(r.primary[0]) / fragments_per_query(exact.primary[0]),
                         fragments_per_query(r.shadow[0]) / fragments_per_query(exact.shadow[0])}) {
      EXPECT_GE(ratio, 1.0 / kk);
      EXPECT_LE(ratio, 1.6 / kk);
    }
    // What falls between the queried rays is lost: wrong primary hits (197 and 573 of 12,288, on
    // other surfaces: t off by 1.19 and 1.20 of the distance), light through thin occluders
    // (false_light 0.0117 and 0.0239 of the shadow rays), never a false shadow.
    expect_about(double(r.hits.wrong_hits), k == 2 ? 197.0 : 573.0, "wrong_hits");
    EXPECT_GT(r.hits.t_rel_err_max, 1.0);
    expect_about(r.shadows.false_light, k == 2 ? 0.0117302 : 0.0238793, "false_light");
    EXPECT_EQ(r.shadows.false_occlusion, 0.0);
  }
}

// visibility_threshold T: a query with at most T samples is invisible, so fewer pairs are visible
// and rendered. Measured, first frame (exact: 2,768 visible, 1,183 rendered; shadow 4,579, 1,548):
// T = 2: 2,742 and 913, shadow 3,378 and 999; T = 8: 1,848 and 580, shadow 1,895 and 561.
TEST(OqApproximationSavings, VisibilityThresholdFindsFewerPairsVisible) {
  const RoomCast exact = cast_room(room_params());
  struct Measured {
    std::uint64_t threshold;
    double visible, rendered, shadow_visible, shadow_rendered, wrong_hits, false_light;
  };
  for (const Measured m :
       {Measured{2, 2742, 913, 3378, 999, 153, 0.00754085}, Measured{8, 1848, 580, 1895, 561, 734, 0.026393}}) {
    SCOPED_TRACE(testing::Message() << "visibility_threshold " << m.threshold);
    OqParams p = room_params();
    p.pairing.visibility_threshold = m.threshold;
    const RoomCast r = cast_room(p);
    EXPECT_LT(r.primary[0].counters.queries_visible, exact.primary[0].counters.queries_visible);
    EXPECT_LT(r.primary[0].counters.pairs_rendered, exact.primary[0].counters.pairs_rendered);
    EXPECT_LT(r.shadow[0].counters.pairs_rendered, exact.shadow[0].counters.pairs_rendered);
    expect_about(double(r.primary[0].counters.queries_visible), m.visible, "queries_visible");
    expect_about(double(r.primary[0].counters.pairs_rendered), m.rendered, "pairs_rendered");
    expect_about(double(r.shadow[0].counters.queries_visible), m.shadow_visible, "shadow queries_visible");
    expect_about(double(r.shadow[0].counters.pairs_rendered), m.shadow_rendered, "shadow pairs_rendered");
    // The pairs seen by at most T rays are lost with their rays: wrong hits on other surfaces
    // (t off by 1.21 of the distance), light through small occluders, never a false shadow.
    expect_about(double(r.hits.wrong_hits), m.wrong_hits, "wrong_hits");
    EXPECT_GT(r.hits.t_rel_err_max, 1.0);
    expect_about(r.shadows.false_light, m.false_light, "false_light");
    EXPECT_EQ(r.shadows.false_occlusion, 0.0);
  }
}

// invisible_requery_interval 3: after the first frame, an invisible leaf is queried only in one
// frame of three. Measured (queries with it / exact, deferred): frame 1 primary 360 / 940, 938;
// shadow 607 / 1,533, 948; frame 2 primary 443 / 489, 712; shadow 676 / 1,554, 1,028. The view
// does not move, so primary rays lose nothing; the shadow rays of frame 2 let light through where
// a deferred leaf would have become visible (false_light 0.00059).
TEST(OqApproximationSavings, InvisibleRequeryIntervalDefersQueries) {
  const RoomCast exact = cast_room(room_params());
  OqParams p = room_params();
  p.pairing.invisible_requery_interval = 3;
  const RoomCast r = cast_room(p);
  EXPECT_EQ(r.primary[0].counters.queries, exact.primary[0].counters.queries);  // frame 0 queries all
  EXPECT_EQ(r.primary[0].counters.queries_deferred, 0u);
  const double primary_queries[] = {360, 443}, primary_deferred[] = {938, 712};
  const double shadow_queries[] = {607, 676}, shadow_deferred[] = {948, 1028};
  for (int f = 1; f < 3; ++f) {
    SCOPED_TRACE(testing::Message() << "frame " << f);
    EXPECT_LT(r.primary[std::size_t(f)].counters.queries, exact.primary[std::size_t(f)].counters.queries);
    EXPECT_LT(r.shadow[std::size_t(f)].counters.queries, exact.shadow[std::size_t(f)].counters.queries);
    expect_about(double(r.primary[std::size_t(f)].counters.queries), primary_queries[f - 1], "queries");
    expect_about(double(r.primary[std::size_t(f)].counters.queries_deferred), primary_deferred[f - 1], "deferred");
    expect_about(double(r.shadow[std::size_t(f)].counters.queries), shadow_queries[f - 1], "shadow queries");
    expect_about(double(r.shadow[std::size_t(f)].counters.queries_deferred), shadow_deferred[f - 1], "shadow deferred");
  }
  EXPECT_EQ(r.hits.wrong_hits, 0u);
  expect_about(r.shadows.false_light, 0.00058651, "false_light");
  EXPECT_EQ(r.shadows.false_occlusion, 0.0);
}

}  // namespace
}  // namespace oqbench::oq
