// The ground truth: agreement with Embree, watertightness, degenerate triangles, ray intervals,
// barycentrics and its traversal counters.
#include "reference/truth_caster.hpp"
#include "reference_test_support.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

CameraPose look(glm::vec3 from, glm::vec3 at, float fov = 60.f) {
  CameraPose p;
  p.position = from;
  p.forward = at - from;
  p.fov_y_deg = fov;
  return p;
}

TEST(Truth, AgreesWithEmbreeOnProceduralScenes) {
  struct Case {
    const char* label;
    Scene scene;
    CameraPose pose;
    glm::vec3 light;
  };
  const Case cases[] = {
      {"grid", make_grid_scene(16), look({0.3f, 1.2f, 1.8f}, {0.f, 0.f, 0.f}), {0.5f, 2.f, 0.5f}},
      {"soup", make_random_soup(3000, 5, 0.02f), look({0.5f, 0.6f, 2.2f}, {0.5f, 0.5f, 0.5f}, 45.f), {2.f, 2.f, 2.f}},
      {"sphere",
       make_uv_sphere(64, 32, glm::vec3(0.f), 1.f),
       look({0.4f, 0.7f, 2.5f}, {0.f, 0.f, 0.f}),
       {3.f, 3.f, 3.f}},
      {"soup-huge", transformed(make_random_soup(3000, 6), 1e6f, glm::vec3(-3e6f)),
       look(glm::vec3(0.5e6f, 0.6e6f, 2.2e6f) - 3e6f, glm::vec3(0.5e6f) - 3e6f, 45.f), glm::vec3(2e6f) - 3e6f},
      {"soup-tiny", transformed(make_random_soup(3000, 7), 1e-4f, glm::vec3(1e-4f)),
       look(glm::vec3(0.5e-4f, 0.6e-4f, 2.2e-4f) + 1e-4f, glm::vec3(0.5e-4f) + 1e-4f, 45.f), glm::vec3(2e-4f) + 1e-4f},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.label);
    const PinholeCamera cam(c.pose, 96, 72);
    const auto truth = test::built("truth", c.scene);
    const auto embree = test::built("embree-single", c.scene);
    const auto th = test::trace_primary(*truth, cam);
    const auto eh = test::trace_primary(*embree, cam);
    const test::Agreement a = test::compare(th, eh);
    // measured 1.0 (both)
    EXPECT_GE(a.with_ties(), 0.9995) << a.same << " same, " << a.ties << " ties of " << a.rays;
    EXPECT_GE(a.strict(), 0.9995) << a.same << " same of " << a.rays;
    ReferenceOptions default_mode;
    default_mode.embree_robust = false;
    const test::Agreement d =
        test::compare(th, test::trace_primary(*test::built("embree-packet16", c.scene, default_mode), cam));
    // measured 1.0
    EXPECT_GE(d.with_ties(), 0.9995) << "Embree's default mode: " << d.same << " same, " << d.ties << " ties of "
                                     << d.rays;
    for (std::size_t i = 0; i < th.size(); ++i)
      if (th[i].prim == eh[i].prim && th[i].hit()) {
        ASSERT_NEAR(th[i].t, eh[i].t, 1e-5f * th[i].t) << "ray " << i;
      }

    // Shadow rays from the truth's primary hits: the same any-hit answers.
    const RayImage shadow = make_shadow_rays(c.scene, th, cam.width(), cam.height(), cam.origin(), c.light);
    const auto ts = test::trace_occluded(*truth, shadow);
    const auto es = test::trace_occluded(*embree, shadow);
    std::size_t active = 0, agree = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (!shadow.rays[i].active()) continue;
      ++active;
      agree += ts[i] == es[i] ? 1 : 0;
    }
    ASSERT_GT(active, 100u);
    // measured 1.0
    EXPECT_GE(double(agree) / double(active), 0.9995) << agree << " of " << active;
  }
}

// Rays from inside a closed mesh through every pixel of six cube faces: a watertight tracer never
// slips through the shared edges and vertices.
TEST(Truth, WatertightFromInsideClosedSpheres) {
  const glm::vec3 dirs[6][2] = {{{1, 0, 0}, {0, 1, 0}},  {{-1, 0, 0}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, 1}},
                                {{0, -1, 0}, {0, 0, 1}}, {{0, 0, 1}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}}};
  struct Sphere {
    glm::vec3 centre;
    float radius;
    glm::vec3 eye;
  };
  for (const Sphere& s :
       {Sphere{{0.f, 0.f, 0.f}, 1.f, {0.f, 0.f, 0.f}}, Sphere{{0.3f, -0.2f, 0.1f}, 0.7f, {0.4f, 0.f, 0.f}},
        Sphere{{1e6f, 2e6f, -1e6f}, 3e5f, {1e6f, 2e6f, -1e6f}},
        Sphere{{1e-4f, 0.f, 0.f}, 3e-5f, {1.1e-4f, 0.f, 0.f}}}) {
    const Scene scene = make_uv_sphere(37, 19, s.centre, s.radius);
    for (const std::string& name : reference_caster_names()) {
      SCOPED_TRACE(name);
      const auto caster = test::built(name, scene);
      std::size_t missed = 0;
      for (const auto& d : dirs) {
        CameraPose pose;
        pose.position = s.eye;
        pose.forward = d[0];
        pose.up = d[1];
        pose.fov_y_deg = 90.f;
        for (const Hit& h : test::trace_primary(*caster, PinholeCamera(pose, 48, 48))) missed += h.hit() ? 0 : 1;
      }
      EXPECT_EQ(missed, 0u) << "radius " << s.radius;
    }
  }
}

TEST(Truth, DegenerateTrianglesAreNeverHit) {
  Scene scene;
  scene.materials.emplace_back();
  // A repeated corner and three collinear corners, both on the ray's path, and a real triangle behind.
  add_flat_triangle(scene, {-1, -1, 0}, {1, 1, 0}, {1, 1, 0}, 0);
  add_flat_triangle(scene, {-1, 0, 1}, {0, 0, 1}, {1, 0, 1}, 0);
  add_flat_triangle(scene, {-1, -1, -1}, {1, -1, -1}, {0, 1, -1}, 0);
  RayImage rays(3, 1);
  rays.rays[0] = Ray{{0, 0, 2}, 0.f, {0, 0, -1}, kInfinity};  // through both degenerate ones
  rays.rays[1] = Ray{{0, 0, 2}, 0.f, {0, 0, -1}, 2.5f};       // stops before the real triangle
  rays.rays[2] = Ray{{-2, 0, 1}, 0.f, {1, 0, 0}, kInfinity};  // along the collinear one
  for (const std::string& name : reference_caster_names()) {
    SCOPED_TRACE(name);
    const auto caster = test::built(name, scene);
    const auto hits = test::trace_closest(*caster, rays);
    EXPECT_EQ(hits[0].prim, 2u);
    EXPECT_NEAR(hits[0].t, 3.f, 1e-6f);
    EXPECT_FALSE(hits[1].hit());
    EXPECT_FALSE(hits[2].hit());
    const auto occ = test::trace_occluded(*caster, rays);
    EXPECT_EQ(occ[0], 1);
    EXPECT_EQ(occ[1], 0);
    EXPECT_EQ(occ[2], 0);
  }
  const Scene soup = make_random_soup(4000, 9, 0.5f);
  const PinholeCamera cam(look({0.5f, 0.5f, 2.f}, {0.5f, 0.5f, 0.5f}, 40.f), 64, 48);
  for (const std::string& name : reference_caster_names()) {
    const auto caster = test::built(name, soup);
    for (const Hit& h : test::trace_primary(*caster, cam))
      if (h.hit()) {
        ASSERT_FALSE(is_degenerate(soup.corner(h.prim, 0), soup.corner(h.prim, 1), soup.corner(h.prim, 2))) << name;
      }
  }
}

TEST(Truth, RayIntervalsBarycentricsAndBothWindings) {
  Scene scene;
  scene.materials.emplace_back();
  add_flat_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);     // facing +z
  add_flat_triangle(scene, {0, 0, -1}, {0, 1, -1}, {1, 0, -1}, 0);  // facing -z
  const glm::vec3 dir(0.f, 0.f, -0.5f);                             // not unit: t is along it
  RayImage rays(6, 1);
  rays.rays[0] = Ray{{0.2f, 0.3f, 1}, 0.f, dir, kInfinity};    // hits the first at t = 2
  rays.rays[1] = Ray{{0.2f, 0.3f, 1}, 0.f, dir, 1.99f};        // stops short
  rays.rays[2] = Ray{{0.2f, 0.3f, 1}, 2.01f, dir, kInfinity};  // starts past it: the second at t = 4
  rays.rays[3] = Ray{{0.2f, 0.3f, -2}, 0.f, -dir, kInfinity};  // from behind: the second, back side first
  rays.rays[4] = Ray{{0.7f, 0.7f, 1}, 0.f, dir, kInfinity};    // outside both
  rays.rays[5] = Ray{{0.2f, 0.3f, 1}, 0.f, dir, 2.01f};        // the first, just
  const std::uint32_t prim[6] = {0, kNoHit, 1, 1, kNoHit, 0};
  const float t[6] = {2.f, 0.f, 4.f, 2.f, 0.f, 2.f};
  for (const std::string& name : reference_caster_names()) {
    SCOPED_TRACE(name);
    const auto caster = test::built(name, scene);
    const auto hits = test::trace_closest(*caster, rays);
    const auto occ = test::trace_occluded(*caster, rays);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(hits[std::size_t(i)].prim, prim[i]) << "ray " << i;
      EXPECT_EQ(occ[std::size_t(i)], prim[i] != kNoHit ? 1 : 0) << "ray " << i;
      if (prim[i] == kNoHit) continue;
      const Hit& h = hits[std::size_t(i)];
      EXPECT_NEAR(h.t, t[i], 1e-6f) << "ray " << i;
      const glm::vec3 p = rays.rays[std::size_t(i)].org + h.t * rays.rays[std::size_t(i)].dir;
      EXPECT_NEAR(glm::distance(p, hit_position(scene, h)), 0.f, 1e-6f) << "ray " << i;
    }
  }
}

TEST(Truth, CountersMeasureTheTraversal) {
  const Scene soup = make_random_soup(20000, 10);
  TruthCaster truth;
  truth.build(soup);
  TruthCaster::Work miss;
  // Misses the root box: one box test, no triangle test.
  EXPECT_FALSE(truth.closest({5, 5, 5}, {1, 0, 0}, 0.0, 1e30, miss).hit());
  EXPECT_EQ(miss.box_tests, 1u);
  EXPECT_EQ(miss.tri_tests, 0u);

  const PinholeCamera cam(look({0.5f, 0.5f, 2.5f}, {0.5f, 0.5f, 0.5f}, 40.f), 40, 30);
  FrameStats stats;
  const auto hits = test::trace_primary(truth, cam, &stats);
  // The frame's counters are the sum of the per-ray work.
  TruthCaster::Work sum;
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      const Hit h = truth.closest(glm::dvec3(cam.origin()), cam.direction_d(x, y), 0.0, 1e300, sum);
      EXPECT_EQ(h.prim, hits[std::size_t(y * cam.width() + x)].prim);
    }
  EXPECT_EQ(stats.counters.at("box_tests"), sum.box_tests);
  EXPECT_EQ(stats.counters.at("tri_tests"), sum.tri_tests);
  // Front-to-back with early-out: a small fraction of the scene per ray, not brute force.
  const double rays = double(hits.size());
  EXPECT_GT(double(sum.tri_tests) / rays, 1.0);
  EXPECT_LT(double(sum.tri_tests) / rays, 0.02 * double(soup.triangle_count()));
  EXPECT_GE(double(sum.box_tests) / rays, 3.0);

  // A root leaf tests every triangle of the scene once per ray that enters it.
  BvhBuildParams one_leaf;
  one_leaf.max_leaf_triangles = 1 << 30;
  TruthCaster flat(one_leaf);
  const Scene small = make_random_soup(50, 11);
  flat.build(small);
  TruthCaster::Work w;
  flat.closest({0.5, 0.5, 3}, {0, 0, -1}, 0.0, 1e30, w);
  EXPECT_EQ(w.box_tests, 1u);
  EXPECT_EQ(w.tri_tests, 50u);

  // Occlusion counts too, and stops early.
  RayImage shadow(1, 1);
  shadow.rays[0] = Ray{{0.5f, 0.5f, 3.f}, 0.f, {0.f, 0.f, -3.f}, 1.f};
  FrameStats occ_stats;
  const auto occ = test::trace_occluded(truth, shadow, &occ_stats);
  TruthCaster::Work closest_work;
  truth.closest({0.5, 0.5, 3}, {0, 0, -3}, 0.0, 1.0, closest_work);
  EXPECT_EQ(occ[0], 1);
  EXPECT_GE(occ_stats.counters.at("box_tests"), 1u);
  EXPECT_LE(occ_stats.counters.at("tri_tests"), closest_work.tri_tests);
}

}  // namespace
}  // namespace oqbench
