// The OQ method's approximate settings (OqParams: visibility_threshold, query_stride,
// invisible_requery_interval, robust_numerics): at their exact defaults nothing moves (the counters
// gate, results/ci/counters.csv, holds them bit for bit); at an approximate value, on a scene built
// so that the approximation must fail, the error metrics (evaluation/metrics.hpp) report the loss.
#include "evaluation/metrics.hpp"
#include "oq_test_support.hpp"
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
      EXPECT_GT(e.wrong_hits, 20u) << "interval " << interval;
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
      EXPECT_GT(e.wrong_hits, 0u) << "of " << rays.rays.size();
  }
}

// A green quad 1 mm in front of a red wall 2 units away: the 32-bit float depth with reversed Z
// (the exact default) keeps the quad, a 16-bit depth (a step of about 6 mm there with near 0.01 and
// far 100) cannot tell them apart and lets the wall through.
TEST(OqApproximations, ShallowFrameDepthLetsTheSurfaceBehindThrough) {
  Scene scene = wall_and_quad(0.f, 0.f, 1.2f, 1.2f);
  for (glm::vec3& p : scene.positions)
    if (p.z == -1.f) p.z = -2.f + 1e-3f;
  scene.materials[0].kd = {0.8f, 0.f, 0.f};
  scene.materials[1].kd = {0.f, 0.8f, 0.f};
  CameraPose pose = front_camera(64, 48).pose();
  pose.near = 0.01f;
  pose.far = 100.f;
  const PinholeCamera cam(pose, 64, 48);
  auto truth = test::truth_for(scene);
  const std::vector<Hit> h = test::primary_hits(*truth, cam);
  auto red_on_quad = [&](FrameDepth depth) {
    OqParams p = test::small_params();
    p.frame_depth = depth;
    OqMethod oq(p);
    oq.build(scene);
    FrameStats s;
    const RgbImage img = oq.render_frame(cam, glm::vec3(0.f, 0.f, 0.5f), s);
    std::size_t quad = 0, red = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (!h[i].hit() || scene.material_ids[h[i].prim] != 1) continue;
      ++quad;
      red += img.pixels[i].r > img.pixels[i].g;
    }
    EXPECT_GT(quad, h.size() / 8);
    return double(red) / double(quad);
  };
  EXPECT_EQ(red_on_quad(FrameDepth::Auto), 0.0);
  EXPECT_EQ(red_on_quad(FrameDepth::Depth32F), 0.0);
  EXPECT_GE(red_on_quad(FrameDepth::Depth16), 0.9);  // measured 1.0: the wall wins every pixel
}

}  // namespace
}  // namespace oqbench::oq
