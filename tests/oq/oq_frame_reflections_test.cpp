// The frame path's mirror reflections (OqParams::frame_reflections): reflection rays built on the
// GPU from the G-buffer and from the previous bounce's hits, cast through the pairing with their
// own QPHs, shadow rays at their hits; checked against rays built on the CPU and against truth.
#include "evaluation/metrics.hpp"
#include "oq_test_support.hpp"
#include "renderer/oq/frame/frame_materials.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/oq/pairing/live_patch_mask.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/scene/obj_loader.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/shading/scatter.hpp"
#include "renderer/whitted/whitted_render.hpp"
#include "renderer/whitted/whitted_tracer.hpp"
#include "secondary_ray_builders.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::closest;

// The box room with its two x walls as facing mirrors (bounces go back and forth between them).
Scene mirror_room() {
  Scene s = make_box_room(4.f);
  for (int k : {0, 1}) {
    s.materials[std::size_t(k)].illum = 3;
    s.materials[std::size_t(k)].ks = glm::vec3(0.8f);
    s.materials[std::size_t(k)].kd = glm::vec3(0.1f);
  }
  return s;
}

PinholeCamera mirror_camera(int w, int h) {
  CameraPose pose;
  pose.position = {0.3f, 0.5f, 1.7f};
  pose.forward = glm::vec3(-1.f, -0.3f, -0.8f);
  pose.fov_y_deg = 75.f;
  return PinholeCamera(pose, w, h);
}

const glm::vec3 kLight(0.6f, 1.5f, 0.4f);

std::map<std::string, std::uint64_t> queries_by_set(const OqMethod& oq) {
  std::map<std::string, std::uint64_t> q;
  for (const RaySetInfo& i : oq.ray_sets())
    q[ray_set_name(i.key) + "/" + std::to_string(i.key.bounce)] = i.last.queries;
  return q;
}

TEST(OqFrameReflections, GpuReflectionRaysMatchTheCpusAndTheirHitsTruth) {
  const Scene scene = mirror_room();
  const PinholeCamera cam = mirror_camera(64, 48);
  OqParams p = test::small_params();
  p.frame_reflections = 2;
  OqMethod oq(p);
  oq.build(scene);
  FrameStats s0;
  oq.render_frame(cam, kLight, s0);
  const OqFramePath& fp = *oq.frame_path();
  ASSERT_EQ(fp.reflection_bounces(), 2);
  ASSERT_EQ(fp.reflection_bounces_cast(), 2);
  const auto first = queries_by_set(oq);
  for (const char* k :
       {"frame:shadow/0", "frame:reflection/0", "frame:shadow/1", "frame:reflection/1", "frame:shadow/2"})
    ASSERT_TRUE(first.contains(k)) << k;

  // Bounce 0 against rays built on the CPU from truth's primary hits by the CPU Whitted rule.
  auto truth = test::truth_for(scene);
  const std::vector<Hit> h0 = test::primary_hits(*truth, cam);
  const std::vector<OpticalProperties> optics = optical_properties(scene);
  const RayImage gpu0 = fp.read_reflection_rays(0);
  std::size_t both = 0, only_one = 0, mirror_pixels = 0;
  const float diag = scene.bounds().diagonal();
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(cam.width()) + std::size_t(x);
      const bool cpu_active = h0[i].hit() && optics[scene.material_ids[h0[i].prim]].reflective;
      mirror_pixels += cpu_active;
      const Ray& g = gpu0.rays[i];
      if (cpu_active != g.active()) {
        ++only_one;  // a pixel on the edge of a mirror: rasterizer and ray disagree on the triangle
        continue;
      }
      if (!cpu_active) continue;
      ++both;
      const SurfacePoint sp = surface_point(scene, h0[i], cam.origin());
      const Scatter sc = scatter(cam.direction(x, y), sp, optics[scene.material_ids[h0[i].prim]]);
      EXPECT_LT(glm::length(g.dir - sc.reflect_dir), 1e-4f) << x << "," << y;
      EXPECT_LT(glm::length(g.org - offset_origin(sp.p, sc.incident_side, diag)), 1e-5f * diag) << x << "," << y;
      EXPECT_EQ(g.tnear, 0.f);
    }
  EXPECT_GT(mirror_pixels, 500u);
  EXPECT_LE(only_one, mirror_pixels / 50);
  EXPECT_GE(both, mirror_pixels * 95 / 100);

  // Every bounce's hits agree with truth on the very rays the GPU made; so do its shadow rays.
  for (int b = 0; b < 2; ++b) {
    SCOPED_TRACE(testing::Message() << "bounce " << b);
    const RayImage rays = fp.read_reflection_rays(b);
    EXPECT_GT(rays.active_count(), 300u);
    EXPECT_GE(test::active_hit_agreement(rays, fp.read_reflection_hits(b), closest(*truth, rays)),
              0.9995);  // measured: 1.0
  }
  // Kept across frames: each set queries less in the second frame.
  FrameStats s1;
  oq.render_frame(cam, kLight, s1);
  for (const auto& [k, q] : queries_by_set(oq)) {
    if (!k.starts_with("frame:")) continue;
    EXPECT_LT(double(q), 0.6 * double(first.at(k))) << k << ": " << q << " vs " << first.at(k);
  }
  EXPECT_LT(s1.counters.at("queries"), s0.counters.at("queries"));
}

TEST(OqFrameReflections, MirrorsChangeOnlyMirrorPixels) {
  const Scene scene = mirror_room();
  const PinholeCamera cam = mirror_camera(48, 36);
  auto render = [&](int bounces) {
    OqParams p = test::small_params();
    p.frame_reflections = bounces;
    OqMethod oq(p);
    oq.build(scene);
    FrameStats s;
    RgbImage img = oq.render_frame(cam, kLight, s);
    for (const char* k : {"gbuffer", "shading", "ray_init", "query", "composite"})
      EXPECT_TRUE(s.pass_ms.contains(k)) << k;
    // The live masks the pairing got from the GPU are the CPU's masks of the same rays.
    const OqFramePath& fp = *oq.frame_path();
    ActivePixelTable active;
    active.set_from_rays(fp.read_shadow_rays(0));
    const ScreenPatchHierarchy sph(cam.width(), cam.height(), p.sph_depth, p.min_patch_pixels);
    EXPECT_EQ(fp.shadow_live_mask(), live_patch_mask(sph, active));
    for (const RaySetInfo& i : oq.ray_sets()) {
      if (i.key != RaySetKey::frame_reflections(i.key.bounce)) continue;
      active.set_from_rays(fp.read_reflection_rays(i.key.bounce));
      EXPECT_EQ(i.live_patches, live_patch_count(sph, live_patch_mask(sph, active)));
      EXPECT_LT(i.live_patches, live_patch_count(sph, {}));  // only the mirrors' patches
      EXPECT_GT(i.last.pairs_skipped, 0u);
    }
    return img;
  };
  const RgbImage plain = render(0), mirrored = render(1);
  auto truth = test::truth_for(scene);
  const std::vector<Hit> h0 = test::primary_hits(*truth, cam);
  std::size_t changed = 0, mirrors = 0;
  for (std::size_t i = 0; i < h0.size(); ++i) {
    const bool mirror = h0[i].hit() && scene.material_ids[h0[i].prim] < 2;
    mirrors += mirror;
    bool differs = false;
    for (int c = 0; c < 3; ++c) differs = differs || plain.pixels[i][c] != mirrored.pixels[i][c];
    if (mirror) changed += differs;
  }
  EXPECT_GT(changed, mirrors * 9 / 10);
  // Other pixels are identical (reflected light is added only where reflection rays start), up to
  // mirror edges, where the rasterizer and truth's ray may pick different triangles.
  std::size_t far_differs = 0;
  for (std::size_t i = 0; i < h0.size(); ++i) {
    if (h0[i].hit() && scene.material_ids[h0[i].prim] < 2) continue;
    for (int c = 0; c < 3; ++c) far_differs += plain.pixels[i][c] != mirrored.pixels[i][c];
  }
  EXPECT_LE(far_differs, h0.size() / 50);
}

// A second bounce writes the shadow rays at its hits into textures of their own: the primary
// surface's shadow rays, which the composite reads, survive every bounce. So a pixel without a
// bounce-1 reflection ray looks exactly as with one bounce, and the frame's primary shadow rays
// are the same with 0, 1 and 2 bounces.
TEST(OqFrameReflections, LaterBouncesKeepThePrimaryShadowRays) {
  const Scene scene = mirror_room();
  const PinholeCamera cam = mirror_camera(48, 36);
  struct Frame {
    RgbImage image;
    RayImage shadows;
    RayImage second;  // bounce-1 reflection rays (bounces >= 2)
  };
  auto render = [&](int bounces) {
    OqParams p = test::small_params();
    p.frame_reflections = bounces;
    auto oq = std::make_unique<OqMethod>(p);
    oq->build(scene);
    FrameStats s;
    Frame f{oq->render_frame(cam, kLight, s), oq->frame_shadow_rays(), {}};
    if (bounces >= 2) f.second = oq->frame_path()->read_reflection_rays(1);
    return f;
  };
  const Frame none = render(0), one = render(1), two = render(2), three = render(3);
  auto same_rays = [](const RayImage& a, const RayImage& b) {
    if (a.rays.size() != b.rays.size()) return false;
    for (std::size_t i = 0; i < a.rays.size(); ++i)
      if (a.rays[i].org != b.rays[i].org || a.rays[i].dir != b.rays[i].dir || a.rays[i].tnear != b.rays[i].tnear ||
          a.rays[i].tfar != b.rays[i].tfar)
        return false;
    return true;
  };
  EXPECT_TRUE(same_rays(none.shadows, one.shadows));
  EXPECT_TRUE(same_rays(none.shadows, two.shadows));
  EXPECT_TRUE(same_rays(none.shadows, three.shadows));
  std::size_t second = 0, differs_without = 0, differs_with = 0;
  for (std::size_t i = 0; i < one.image.pixels.size(); ++i) {
    const bool has_second = two.second.rays[i].active();
    second += has_second;
    const bool differs = one.image.pixels[i] != two.image.pixels[i];
    (has_second ? differs_with : differs_without) += differs;
  }
  ASSERT_GT(second, one.image.pixels.size() / 20);  // the facing mirrors: many second bounces
  EXPECT_EQ(differs_without, 0u);
  EXPECT_GT(differs_with, second / 2);  // the second bounce adds light
}

TEST(OqFrameReflections, ShadowRaysOfBackgroundAndUnlitPixelsAreNeverQueried) {
  const Scene scene = make_grid_scene(8);
  CameraPose pose;
  pose.position = {0.3f, 0.6f, 1.6f};
  pose.forward = glm::vec3(0.f, 0.2f, 0.f) - pose.position;  // the horizon across the image
  pose.fov_y_deg = 60.f;
  const PinholeCamera cam(pose, 64, 48);
  OqParams p = test::small_params();
  p.sph_depth = 4;
  OqMethod oq(p);
  oq.build(scene);
  FrameStats s;
  oq.render_frame(cam, glm::vec3(1.5f, 0.45f, 1.2f), s);
  const OqFramePath& fp = *oq.frame_path();
  const RayImage rays = fp.read_shadow_rays(0);
  ActivePixelTable active;
  active.set_from_rays(rays);
  const ScreenPatchHierarchy sph(cam.width(), cam.height(), p.sph_depth, p.min_patch_pixels);
  EXPECT_EQ(fp.shadow_live_mask(), live_patch_mask(sph, active));
  EXPECT_LT(live_patch_count(sph, fp.shadow_live_mask()), live_patch_count(sph, {}) * 9 / 10);
  EXPECT_GT(oq.last_counters().pairs_skipped, 0u);
  // And the shadows themselves agree with truth on the GPU's rays.
  auto truth = test::truth_for(scene);
  std::vector<std::uint8_t> got(rays.rays.size());
  FrameStats t;
  oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, got, t);
  EXPECT_GE(shadow_agreement(rays, got, test::occluded(*truth, rays)), 0.9995);  // measured: 1.0
}

TEST(OqFrameReflections, NoMirrorsNoReflectionRays) {
  const Scene scene = make_box_room(4.f);
  OqParams p = test::small_params();
  p.frame_reflections = 3;
  OqMethod oq(p);
  oq.build(scene);
  FrameStats s;
  oq.render_frame(mirror_camera(32, 24), kLight, s);
  EXPECT_EQ(oq.frame_path()->reflection_bounces(), 0);
  for (const RaySetInfo& i : oq.ray_sets()) EXPECT_EQ(ray_set_name(i.key), "frame:shadow");
  EXPECT_EQ(oq.ray_sets().size(), 1u);
}

TEST(OqFrameReflections, MaterialMappingMatchesTheShadingLibrary) {
  for (int illum = 0; illum <= 10; ++illum)
    for (float d : {1.f, 0.4f})
      for (glm::vec3 ks : {glm::vec3(0.f), glm::vec3(0.5f, 0.2f, 0.f), glm::vec3(2.f)})
        for (float ns : {0.f, 50.f})
          for (float ni : {1.f, 1.5f, 0.f})
            for (glm::vec3 tf : {glm::vec3(1.f), glm::vec3(0.f)}) {
              Material m;
              m.illum = illum;
              m.d = d;
              m.ks = ks;
              m.ns = ns;
              m.ni = ni;
              m.tf = tf;
              const OpticalProperties o = optical_properties(m);
              const FrameMaterialOptics f = frame_material_optics(m);
              SCOPED_TRACE(testing::Message() << "illum " << illum << " d " << d << " ks " << ks.x << " ns " << ns
                                              << " ni " << ni << " tf " << tf.x);
              EXPECT_EQ(f.mirror, o.reflective ? o.mirror : glm::vec3(0.f));
              EXPECT_EQ(f.fresnel_ior, o.fresnel ? o.ior : 0.f);
              EXPECT_EQ(f.direct, o.direct);
            }
}

// The frame path and the CPU Whitted tracer shade with one ShadingParams (what frame_loop passes
// both): a min_throughput above the mirrors' weight (0.8) removes the reflection rays from both,
// and the ambient intensity reaches the frame's composite as it reaches truth's direct light.
TEST(OqFrameReflections, TheFramePathHonoursTheShadingParameters) {
  const Scene scene = mirror_room();
  const int w = 96, h = 72;
  const PinholeCamera cam = mirror_camera(w, h);
  auto truth = test::truth_for(scene);
  OqParams p = test::small_params();
  p.frame_reflections = 1;
  for (float min_throughput : {1e-3f, 0.85f}) {
    SCOPED_TRACE(testing::Message() << "min_throughput " << min_throughput);
    WhittedParams wp;
    wp.max_depth = 1;
    wp.min_throughput = min_throughput;
    const WhittedTracer tracer(scene, optical_properties(scene), kLight, wp);
    const RayTree tree = trace_ray_tree(*truth, tracer, cam);
    const auto set = tree.find(RayType::reflection, 0);
    const std::size_t cpu = set ? tree.sets[*set].active : 0;
    OqMethod oq(p);
    oq.build(scene);
    FrameStats s;
    oq.render_frame(cam, kLight, s, tracer.params());
    const std::size_t gpu = oq.frame_path()->read_reflection_rays(0).active_count();
    if (min_throughput < 0.8f) {
      EXPECT_GT(cpu, 500u);
      EXPECT_EQ(gpu, cpu);  // measured: 3,936 both
    } else {
      EXPECT_EQ(cpu, 0u);
      EXPECT_EQ(gpu, 0u);
      EXPECT_EQ(oq.frame_path()->reflection_bounces_cast(), 0);
    }
  }
  // Ambient 0.3 instead of 0.1, in the frame and in truth's direct light (no reflections).
  ShadingParams bright;
  bright.ambient = 0.3f;
  OqMethod oq(test::small_params());
  oq.build(scene);
  FrameStats s;
  const RgbImage frame = oq.render_frame(cam, kLight, s, bright);
  const test::TruthDirect direct = test::truth_direct(scene, *truth, cam, kLight);
  const double same = psnr_db(rmse(frame, direct.image(scene, cam, kLight, bright)));
  const double other = psnr_db(rmse(frame, direct.image(scene, cam, kLight)));
  EXPECT_GT(same, 56.0);          // measured 59.2 dB (the 8-bit frame)
  EXPECT_LT(other, same - 10.0);  // measured 23.5 dB against ambient 0.1
}

// The reflected frame (frame_reflections = N) against truth's Whitted composite of the same
// model: N mirror bounces, no refraction (the frame path shades glass as opaque), shadows. The
// frame without reflections against the same image shows what the mirrors add.
struct ReflectedFrameError {
  double psnr_db = 0.0;         // the reflected frame against that composite
  double direct_psnr_db = 0.0;  // the frame without reflections against it: what the mirrors add
  double fewer_psnr_db = 0.0;   // the frame of N - 1 bounces against it: what the last bounce adds
  std::size_t off_pixels = 0;   // pixels of the reflected frame more than 2/255 off in a channel
};

std::size_t pixels_off(const RgbImage& a, const RgbImage& b, float by) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 d = glm::abs(a.pixels[i] - b.pixels[i]);
    n += std::max(d.x, std::max(d.y, d.z)) > by;
  }
  return n;
}

ReflectedFrameError reflected_frame_error(const Scene& scene, const PinholeCamera& cam, const glm::vec3& light,
                                          int bounces) {
  auto truth = test::truth_for(scene);
  WhittedParams wp;
  wp.max_depth = bounces;
  wp.refraction = false;
  const WhittedTracer tracer(scene, optical_properties(scene), light, wp);
  const RgbImage reference = render_whitted(*truth, tracer, cam);
  auto frame = [&](int n) {
    OqParams p = test::small_params();
    p.frame_reflections = n;
    OqMethod oq(p);
    oq.build(scene);
    FrameStats s;
    return oq.render_frame(cam, light, s, tracer.params());
  };
  ReflectedFrameError e;
  const RgbImage reflected = frame(bounces);
  e.psnr_db = psnr_db(rmse(reflected, reference));
  e.off_pixels = pixels_off(reflected, reference, 2.f / 255.f);
  e.direct_psnr_db = psnr_db(rmse(frame(0), reference));
  e.fewer_psnr_db = bounces > 1 ? psnr_db(rmse(frame(bounces - 1), reference)) : e.direct_psnr_db;
  return e;
}

TEST(OqFrameReflections, TheReflectedFrameIsTruthsWhittedImageInTheDefaultRoom) {
  const Scene room = make_default_room({.object_triangles = 2000});
  const PinholeCamera cam(default_room_camera(), 160, 120);
  for (int bounces : {1, 3}) {
    SCOPED_TRACE(testing::Message() << bounces << " bounces");
    const ReflectedFrameError e = reflected_frame_error(room, cam, default_room_light(), bounces);
    // Measured 58.52 dB with 1 and with 3 bounces (8-bit quantisation alone allows 59), 21.0 dB
    // without reflections; 1 pixel of 19,200 more than 2/255 off. Reflected light 5% too bright
    // (a mutation of reflect_shade.frag.glsl) gives 46.8 dB and 870 pixels.
    EXPECT_GE(e.psnr_db, 57.5);
    EXPECT_LE(e.off_pixels, 4u);
    EXPECT_LT(e.direct_psnr_db, e.psnr_db - 30.0);
  }
}

// Facing mirrors: every bounce adds light, so 1, 2 and 3 bounces are three different images.
TEST(OqFrameReflections, TheReflectedFrameIsTruthsWhittedImageBetweenFacingMirrors) {
  const Scene scene = mirror_room();
  const PinholeCamera cam = mirror_camera(96, 72);
  for (int bounces : {1, 2, 3}) {
    SCOPED_TRACE(testing::Message() << bounces << " bounces");
    const ReflectedFrameError e = reflected_frame_error(scene, cam, kLight, bounces);
    // Measured 58.79 / 58.76 / 58.76 dB, no pixel more than 2/255 off; one bounce fewer gives
    // 13.0 / 21.5 / 28.8 dB.
    EXPECT_GE(e.psnr_db, 57.5);
    EXPECT_LE(e.off_pixels, 2u);
    EXPECT_LT(e.fewer_psnr_db, e.psnr_db - 25.0);
  }
}

TEST(OqFrameReflections, TheReflectedFrameIsTruthsWhittedImageInTheMirrorCornellBox) {
  const auto path = test::shared_scenes_dir() / "cornell_box" / "CornellBox-Mirror.obj";
  OQ_REQUIRE_FILE(path);
  const Scene scene = load_obj(path);
  CameraPose pose;  // configs/cornellbox-mirror.toml's view and light
  pose.position = {0.f, 1.f, 2.6f};
  pose.forward = glm::vec3(0.f, 0.f, -2.6f);
  pose.fov_y_deg = 50.f;
  pose.near = 0.001f;
  pose.far = 20.f;
  const PinholeCamera cam(pose, 128, 128);
  for (int bounces : {1, 3}) {
    SCOPED_TRACE(testing::Message() << bounces << " bounces");
    const ReflectedFrameError e = reflected_frame_error(scene, cam, {-0.005f, 1.95f, -0.03f}, bounces);
    // Measured 36.97 dB with 1 and with 3 bounces, 19.3 dB without reflections. The error is a few
    // dozen edge pixels (of the light's frame in the ceiling, a block's edge on the floor) where
    // the rasterized surface and truth's ray meet different triangles; the frame without mirrors
    // reaches 35 dB against truth's direct light there too. 17 pixels of 16,384 more than 2/255
    // off; with reflected light 5% too bright 36.4 dB (the edges dominate) but 494 pixels.
    EXPECT_GE(e.psnr_db, 36.0);
    EXPECT_LE(e.off_pixels, 26u);
    EXPECT_LT(e.direct_psnr_db, e.psnr_db - 15.0);
  }
}

}  // namespace
}  // namespace oqbench::oq
