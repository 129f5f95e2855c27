// The frame path (render_frame) at the extremes the ray-cast tests use: tiny (1e-4) and huge (1e4,
// 1e6) scales, far from the origin (translated by ~1e6, where a float's step is 1/16), and grazing
// views; held to the bar of the ordinary scenes (oq_frame_path_test.cpp): >= 45 dB against truth's
// frame and >= 99.9% of the lit decisions truth's. Besides: the frame's GPU-built shadow rays are
// the CPU's (make_shadow_rays from truth's primary hits) bit for bit, and the frame's lit decisions
// are those of the OQ method's own cast of the CPU-built rays (trace_occluded): the frame path is
// exactly as robust as the ray casts.
#include "evaluation/frame_accuracy.hpp"
#include "evaluation/metrics.hpp"
#include "evaluation/side_by_side.hpp"
#include "oq_test_support.hpp"
#include "renderer/oq/frame/frame_pass.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/shading/phong.hpp"
#include "renderer/shading/scatter.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "secondary_ray_builders.hpp"
#include "test_images.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace oqbench::oq {
namespace {

struct Extreme {
  const char* label;
  Scene scene;
  CameraPose pose;
  glm::vec3 light;
};

// The case with every position scaled and moved: scene, camera (near and far too) and light.
Extreme scaled(const char* label, const Scene& scene, CameraPose pose, glm::vec3 light, float scale, glm::vec3 offset) {
  pose.position = scale * pose.position + offset;
  pose.near *= scale;
  pose.far *= scale;
  Scene s = transformed(scene, scale, offset);
  s.name = label;
  return {label, std::move(s), pose, scale * light + offset};
}

CameraPose look(glm::vec3 from, glm::vec3 at, float fov, float near, float far) {
  CameraPose p;
  p.position = from;
  p.forward = at - from;
  p.fov_y_deg = fov;
  p.near = near;
  p.far = far;
  return p;
}

// make_grid_scene(6) seen from above a corner (as scaled_grid), the light in no face's plane.
Extreme grid(const char* label, float scale, glm::vec3 offset) {
  return scaled(label, make_grid_scene(6), look({0.3f, 1.2f, 2.2f}, {0.f, 0.f, 0.f}, 55.f, 0.01f, 1000.f),
                {0.4f, 2.f, 0.3f}, scale, offset);
}
// The arcade hall (Sibenik's nave: pillars between the light and the floors, a carpet 5 mm thick).
Extreme hall(const char* label, glm::vec3 offset) {
  return scaled(label, make_arcade_hall(), hall_camera_pose(), hall_light(), 1.f, offset);
}
// The hall seen with the eye 1 cm above its floor, looking along it: the floor meets the camera
// rays at angles down to 1e-4 rad, the shadow rays leave it 64 float steps up.
Extreme grazing_hall(const char* label, glm::vec3 offset) {
  return scaled(label, make_arcade_hall(), look({1.f, 0.01f, 0.7f}, {60.f, 0.f, -0.3f}, 65.f, 0.001f, 150.f),
                hall_light(), 1.f, offset);
}

struct FrameFigures {
  double psnr_db = 0.0;
  double own_rays = 0.0;              // the frame's rays: the pairing against truth on the same rays
  double exact = 0.0;                 // the frame's lit decisions against truth's from its exact hits
  std::size_t lit = 0, shadowed = 0;  // truth's, to show the view has both
  std::size_t rays = 0;               // pixels where the CPU or the GPU builds a shadow ray
  std::size_t identical_rays = 0;     // ... both, bit for bit the same
  std::size_t unlike_ray_casts = 0;   // pixels with the same ray (or none) lit otherwise than by trace_occluded
  double identical() const { return rays ? double(identical_rays) / double(rays) : 1.0; }
};

constexpr int kW = 160, kH = 120;

FrameFigures measure(const Extreme& c) {
  const PinholeCamera cam(c.pose, kW, kH);
  auto truth = test::truth_for(c.scene);
  const std::vector<Hit> primary = test::primary_hits(*truth, cam);
  const RayImage cpu = make_shadow_rays(c.scene, primary, kW, kH, cam.origin(), c.light);
  std::vector<std::uint8_t> cpu_occ(cpu.rays.size());
  FrameStats ts;
  truth->trace_occluded(RaySet{RayType::shadow, 0}, cpu, cpu_occ, ts);
  const RgbImage expected = shade_direct(c.scene, cam, c.light, primary, &cpu, cpu_occ);

  OqMethod oq(test::test_params());
  oq.build(c.scene);
  FrameStats s;
  const RgbImage got = oq.render_frame(cam, c.light, s);
  const std::vector<std::uint8_t> truth_lit = lit_pixels(cpu, cpu_occ);
  const FrameShadowAgreement a = frame_shadow_agreement(oq, *truth, truth_lit, primary);
  if (const char* dir = std::getenv("OQ_TEST_IMAGE_DIR"))  // to look at: frame | truth
    oqbench::test::write_pfm(side_by_side(got, expected),
                             std::filesystem::path(dir) / (std::string(c.label) + "-frame"));
  // The same CPU-built rays cast by the OQ method as a ray caster.
  std::vector<std::uint8_t> oq_cpu_occ(cpu.rays.size());
  FrameStats os;
  oq.trace_occluded(RaySet{RayType::shadow, 0}, cpu, oq_cpu_occ, os);

  FrameFigures f;
  f.psnr_db = psnr_db(rmse(got, expected));
  f.own_rays = a.own_rays;
  f.exact = a.exact;
  const RayImage gpu = oq.frame_shadow_rays();
  const std::vector<std::uint8_t> gpu_occ = oq.frame_shadow_occluded();
  for (std::size_t i = 0; i < cpu.rays.size(); ++i) {
    const Ray& r = cpu.rays[i];
    const Ray& g = gpu.rays[i];
    f.lit += truth_lit[i];
    f.shadowed += r.active() && cpu_occ[i] ? 1 : 0;
    const bool identical = r.active() && g.active() && std::memcmp(&r.org, &g.org, sizeof r.org) == 0 &&
                           std::memcmp(&r.dir, &g.dir, sizeof r.dir) == 0 && r.tnear == g.tnear && r.tfar == g.tfar;
    // Where the frame has the CPU's ray (or neither has one), it must decide as the ray casts do.
    if (identical || (!r.active() && !g.active()))
      f.unlike_ray_casts += (g.active() && !gpu_occ[i]) != (r.active() && !oq_cpu_occ[i]) ? 1 : 0;
    if (!r.active() && !g.active()) continue;
    ++f.rays;
    f.identical_rays += identical ? 1 : 0;
  }
  std::printf(
      "measured %s %dx%d: psnr %.2f dB, own rays %.6f, exact %.6f (lit %zu, shadowed %zu of %d); "
      "GPU rays bit-identical to the CPU's %zu of %zu (%.6f), lit decisions unlike the ray casts' %zu\n",
      c.label, kW, kH, f.psnr_db, f.own_rays, f.exact, f.lit, f.shadowed, kW * kH, f.identical_rays, f.rays,
      f.identical(), f.unlike_ray_casts);
  return f;
}

// The bar of the ordinary scenes, and per case the figures measured here (llvmpipe) a little under.
struct Bar {
  double psnr_db = 45.0;
  double exact = 0.999;
};

void expect_frame_holds(const Extreme& c, Bar bar) {
  SCOPED_TRACE(c.label);
  const FrameFigures f = measure(c);
  // The view has both lit and shadowed surfaces.
  EXPECT_GT(f.lit, std::size_t(kW * kH / 10));
  EXPECT_GT(f.shadowed, std::size_t(15));
  EXPECT_GE(f.psnr_db, std::max(45.0, bar.psnr_db));
  EXPECT_GE(f.exact, std::max(0.999, bar.exact));
  // Every GPU-built ray is the CPU's (measured: all of them; a GL implementation whose double
  // division or square root rounds otherwise may round a rare u or v the other way), and where it
  // is, the frame decides as the ray casts do: the few pixels where the frame differs from truth
  // are the OQ method's own float ties, which its ray casts share.
  EXPECT_GE(f.identical(), 0.999);
  EXPECT_EQ(f.unlike_ray_casts, 0u);
}

// Measured with the fixed frame path (llvmpipe), then before it (today's shaders: the G-buffer's
// view from glm::lookAt(eye, eye + forward) and world-space vertices, barycentrics in float):
// see each case. Margins: 2 dB under a measured 58-61 dB (8-bit quantisation: 59 dB at best), 0.3 dB
// under the hall's 47.2 dB, and the bar itself for the far grid (45.37: one pixel, below).
TEST(OqFrameExtremes, TinyScene) {
  // Fixed: 58.46 dB, exact 1.000000, 5184 of 5184 rays bit-identical. Before: 58.46 dB, exact
  // 1.000000, 829 of 5184 rays identical (the others 1-4 float steps off).
  expect_frame_holds(grid("grid-tiny", 1e-4f, {3e-4f, -2e-4f, 5e-4f}), {56.0, 0.9999});
}

TEST(OqFrameExtremes, HugeScenes) {
  // Fixed: 58.46 dB, exact 1.000000, all rays identical, both. Before: 1e4: 29.65 dB, 0.986018;
  // 1e6: 11.80 dB, 0.455946 (the G-buffer looked up to 10 degrees away from the camera rays).
  expect_frame_holds(grid("grid-huge", 1e4f, {3e4f, -2e4f, 5e4f}), {56.0, 0.9999});
  expect_frame_holds(grid("grid-1e6", 1e6f, {3e6f, -2e6f, 5e5f}), {56.0, 0.9999});
}

TEST(OqFrameExtremes, FarFromTheOrigin) {
  // The hall and the grid (50 times larger: boxes 7.5 to 25 units high) moved 1e6 away. Fixed:
  // hall 47.18 dB, exact 0.999877; grid 45.37 dB, exact 0.999812; all rays identical. The 2 and 1
  // pixels off are shadow rays through a pillar's or box's corner edge at 1/16 float steps, where
  // the OQ method's float triangle test (conservative) and truth's double one differ: its ray casts
  // give the same (own rays 0.999857, 0.999807). Before: hall 22.98 dB, exact 0.949631; grid
  // 17.36 dB, 0.869350; with the G-buffer's view fixed but barycentrics in float: hall 33.86 dB,
  // 0.996481 (origins one float step off move shadow edges).
  expect_frame_holds(hall("hall-far", {1e6f, 0.f, -1e6f}), {46.9, 0.9998});
  expect_frame_holds(grid("grid-far", 50.f, {1e6f, 1e6f, -1e6f}), {45.0, 0.9998});
}

TEST(OqFrameExtremes, GrazingViews) {
  // Fixed: 60.68 dB and 60.38 dB, exact 1.000000, all rays identical. Before: near the origin
  // 60.68 dB, 1.000000 (4072 of 14160 rays identical); moved 1e6 away 22.28 dB, 0.931292.
  expect_frame_holds(grazing_hall("hall-grazing", glm::vec3(0.f)), {58.5, 0.9999});
  expect_frame_holds(grazing_hall("hall-grazing-far", {1e6f, 0.f, -1e6f}), {58.3, 0.9999});
}

// The frame path's mirror reflections moved 1e6 away: the box room (10 times larger) with facing
// mirror walls. Bounce 0's GPU-built reflection rays against the CPU Whitted rule from truth's
// primary hits, and every bounce's hits against truth on the GPU's own rays.
TEST(OqFrameExtremes, ReflectionRaysFarFromTheOrigin) {
  Scene room = make_box_room(4.f);
  for (int k : {0, 1}) {
    room.materials[std::size_t(k)].illum = 3;
    room.materials[std::size_t(k)].ks = glm::vec3(0.8f);
    room.materials[std::size_t(k)].kd = glm::vec3(0.1f);
  }
  const Extreme c = scaled("mirror-room-far", room, look({0.3f, 0.5f, 1.7f}, {-0.7f, 0.2f, 0.9f}, 75.f, 0.01f, 100.f),
                           {0.6f, 1.5f, 0.4f}, 10.f, {1e6f, -1e6f, 1e6f});
  const PinholeCamera cam(c.pose, kW / 2, kH / 2);
  OqParams p = test::test_params();
  p.frame_reflections = 2;
  OqMethod oq(p);
  oq.build(c.scene);
  FrameStats s;
  oq.render_frame(cam, c.light, s);
  const OqFramePath& fp = *oq.frame_path();
  ASSERT_EQ(fp.reflection_bounces_cast(), 2);
  auto truth = test::truth_for(c.scene);
  const std::vector<Hit> h0 = test::primary_hits(*truth, cam);
  const std::vector<OpticalProperties> optics = optical_properties(c.scene);
  const RayImage gpu0 = fp.read_reflection_rays(0);
  const float diag = c.scene.bounds().diagonal();
  std::size_t mirror = 0, same = 0, only_one = 0;
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(cam.width()) + std::size_t(x);
      const bool cpu = h0[i].hit() && optics[c.scene.material_ids[h0[i].prim]].reflective;
      const Ray& g = gpu0.rays[i];
      mirror += cpu;
      if (cpu != g.active()) {
        ++only_one;
        continue;
      }
      if (!cpu) continue;
      const SurfacePoint sp = surface_point(c.scene, h0[i], cam.origin());
      const Scatter sc = scatter(cam.direction(x, y), sp, optics[c.scene.material_ids[h0[i].prim]]);
      const glm::vec3 o = offset_origin(sp.p, sc.incident_side, diag);
      same += std::memcmp(&o, &g.org, sizeof o) == 0 ? 1 : 0;
      EXPECT_LT(glm::length(g.dir - sc.reflect_dir), 1e-4f) << x << "," << y;
    }
  std::printf("measured %s: %zu mirror pixels, %zu GPU origins bit-identical to the CPU's, %zu only one side\n",
              c.label, mirror, same, only_one);
  // Measured: 2729 mirror pixels, all 2729 origins the CPU's bit for bit, none on one side only.
  // Before (today's shaders): 1160 of them bit-identical, 31 pixels with a ray on one side only.
  EXPECT_GT(mirror, 2000u);
  EXPECT_LE(only_one, mirror / 200);
  EXPECT_GE(same, mirror * 999 / 1000);
  for (int b = 0; b < 2; ++b) {
    SCOPED_TRACE(testing::Message() << "bounce " << b);
    const RayImage rays = fp.read_reflection_rays(b);
    const std::vector<Hit> frame_hits = fp.read_reflection_hits(b);
    const double agree = test::active_hit_agreement(rays, frame_hits, test::closest(*truth, rays));
    const std::vector<Hit> cast = test::closest(oq, rays);  // the same rays cast by the OQ method
    std::size_t unlike_cast = 0;
    for (std::size_t i = 0; i < cast.size(); ++i) unlike_cast += frame_hits[i].prim != cast[i].prim ? 1 : 0;
    std::printf("measured %s bounce %d: %zu rays, hits agreeing with truth %.6f, unlike the ray cast's %zu\n", c.label,
                b, rays.active_count(), agree, unlike_cast);
    // Measured: 0.998168 (5 of 2729) and 0.997413 (2 of 773): rays whose offset origin, in a corner,
    // rounds onto the neighbouring wall's plane (a float step is 1/16 there), which truth hits at
    // t ~ 1e-15 and the OQ method's float test misses (or the other way round); its ray casts of
    // the same rays answer the same, as the next line checks. The CPU rule's own ties.
    EXPECT_GE(agree, 0.996);
    EXPECT_EQ(unlike_cast, 0u);
  }
}

// PinholeCamera's double camera vectors, as frame_common.glsl's camera_direction_d combines them,
// build direction_d's rays bit for bit (the exact surface's barycentrics come from those rays).
TEST(OqFrameExtremes, DoubleCameraVectorsAreTruths) {
  for (const Extreme& c :
       {grid("g", 1e6f, {3e6f, -2e6f, 5e5f}), hall("h", {1e6f, 0.f, -1e6f}), grazing_hall("z", glm::vec3(0.f))}) {
    const PinholeCamera cam(c.pose, 33, 17);
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width(); ++x) {
        const double sx = double(x) + 0.5 - 0.5 * double(cam.width());
        const double sy = 0.5 * double(cam.height()) - double(y) - 0.5;
        const glm::dvec3 d = glm::normalize(cam.forward_d() + sx * cam.du_d() + sy * cam.dv_d());
        const glm::dvec3 t = cam.direction_d(x, y);
        ASSERT_TRUE(d.x == t.x && d.y == t.y && d.z == t.z) << c.label << " pixel " << x << "," << y;
      }
  }
}

}  // namespace
}  // namespace oqbench::oq
