// Every Embree variant and the OQ method render the same Whitted image as the ground truth: on its own rays
// (render_whitted) and on the shared rays of a setup caster, as the harness times them.
#include "bench/camera_build.hpp"
#include "bench/config.hpp"
#include "bench/metrics.hpp"
#include "bench/scene_source.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/oq/oq_method.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/whitted/whitted_render.hpp"
#include "test_support.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace oqbench {
namespace {

const std::vector<std::string> kEmbree = {"embree-single", "embree-packet4", "embree-packet8", "embree-packet16"};

// The OQ method comes through the same RayCaster interface (on llvmpipe here).
std::unique_ptr<RayCaster> make_caster(const std::string& name) {
  if (name == "oq") return std::make_unique<oq::OqMethod>(oq::OqParams{});
  return make_reference_caster(name);
}

struct Case {
  Scene scene;
  glm::vec3 light{0.f};
  CameraPose pose;
};

Case from_config(const std::string& name, int width, int height) {
  const BenchConfig c = load_config(test::source_dir() / "configs" / name,
                                    {fmt::format("render.width={}", width), fmt::format("render.height={}", height)});
  Case k;
  k.scene = load_scene(c.scene);
  k.light = scene_light(c.scene, k.scene);
  k.pose = make_camera_path(c.camera, default_pose(c.scene, k.scene))->at(0);
  return k;
}

std::filesystem::path cornell(const std::string& file) { return test::shared_scenes_dir() / "cornell_box" / file; }

// Clear glass and water (their MTL Tf of 0.1 would hide refraction errors in the PSNR).
std::vector<OpticalProperties> clear_glass(const Scene& s) {
  std::vector<OpticalProperties> o = optical_properties(s);
  for (std::size_t i = 0; i < o.size(); ++i)
    if (o[i].refractive) {
      MaterialOverride v;
      v.transmission = glm::vec3(0.9f);
      o[i] = apply_override(o[i], v);
    }
  return o;
}

// Like set_agreement, but a hit on a different triangle of the same material at the same distance
// counts as agreeing: CornellBox-Mirror's blocks have every face twice (coincident duplicates).
double surface_agreement(const Scene& scene, const RayTree& tree, std::size_t set, const RayTreeResults& a,
                         const RayTreeResults& b) {
  const RayTreeSet& s = tree.sets[set];
  if (s.occlusion()) return set_agreement(tree, set, a, b);
  std::size_t active = 0, agree = 0;
  for (std::size_t i = 0; i < s.rays.rays.size(); ++i) {
    if (!s.rays.rays[i].active()) continue;
    ++active;
    const Hit& x = a.hits[set][i];
    const Hit& y = b.hits[set][i];
    agree += x.prim == y.prim || (x.hit() && y.hit() && scene.material_ids[x.prim] == scene.material_ids[y.prim] &&
                                  std::abs(x.t - y.t) <= 1e-5f * std::max(1.f, y.t));
  }
  return active ? double(agree) / double(active) : 1.0;
}

// Each method renders alone (its own rays), then answers the shared rays of `frames` frames (the
// same view: methods that keep state across frames, like the OQ method's query-pair hierarchies,
// must give the same answers again).
void expect_all_agree(const Case& k, int width, int height, double min_psnr,
                      const std::vector<std::string>& methods = kEmbree, int frames = 1) {
  WhittedParams params;
  params.max_depth = 3;
  const WhittedTracer tracer(k.scene, clear_glass(k.scene), k.light, params);
  const PinholeCamera camera(k.pose, width, height);
  auto truth = make_reference_caster("truth");
  truth->build(k.scene);
  const RgbImage truth_own = render_whitted(*truth, tracer, camera);

  // The harness's way: one shared ray tree from embree-packet16's hits.
  auto setup = make_reference_caster("embree-packet16");
  setup->build(k.scene);
  const RayTree tree = trace_ray_tree(*setup, tracer, camera);
  std::size_t secondary = 0;
  for (const RayTreeSet& s : tree.sets)
    if (s.type == RayType::reflection || s.type == RayType::refraction) secondary += s.active;
  EXPECT_GT(secondary, std::size_t(width) * std::size_t(height) / 20) << "the view sees mirrors and glass";
  const RayTreeResults truth_shared = trace_tree(*truth, camera, tree);
  const RgbImage truth_image = tracer.composite(tree, truth_shared);

  for (const std::string& name : methods) {
    auto m = make_caster(name);
    m->build(k.scene);
    const double own = psnr_db(rmse(render_whitted(*m, tracer, camera), truth_own));
    EXPECT_GE(own, min_psnr) << name << " on its own rays";
    for (int f = 0; f < frames; ++f) {
      const RayTreeResults r = trace_tree(*m, camera, tree);
      const double shared = psnr_db(rmse(tracer.composite(tree, r), truth_image));
      EXPECT_GE(shared, min_psnr) << name << " on the shared rays, frame " << f;
      for (std::size_t i = 0; i < tree.sets.size(); ++i) {
        const RayTreeSet& s = tree.sets[i];
        EXPECT_GE(surface_agreement(k.scene, tree, i, r, truth_shared), 0.9998)  // measured >= 0.999896
            << name << " " << ray_type_name(s.type) << " bounce " << s.bounce << ", frame " << f;
      }
      std::printf("  %-16s own %6.1f dB  shared %6.1f dB (frame %d)\n", name.c_str(), own, shared, f);
    }
  }
}

// The default room with a 3000-triangle knot, its light and its view.
Case default_room_case() {
  DefaultRoomParams p;
  p.object_triangles = 3000;
  Case k;
  k.scene = make_default_room(p);
  k.light = default_room_light();
  k.pose = default_room_camera();
  return k;
}

TEST(WhittedAccuracy, DefaultRoom) {
  expect_all_agree(default_room_case(), 128, 96, 130.0);  // measured 137.9 dB (float rounding)
}

TEST(WhittedAccuracy, CornellBoxSphere) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Sphere.obj"));
  expect_all_agree(from_config("cornellbox-sphere.toml", 160, 120), 160, 120, 125.0);  // measured 132.0
}

TEST(WhittedAccuracy, CornellBoxWater) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Water.obj"));
  expect_all_agree(from_config("cornellbox-water.toml", 160, 120), 160, 120, 125.0);  // measured 130.7
}

TEST(WhittedAccuracy, CornellBoxMirror) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Mirror.obj"));
  // The config's camera (x = 0, y = 1) sees the floor / right-wall edge (x = 1, y = 0) along the
  // image diagonal: with an even width and height, the diagonal pixels' rays meet that edge exactly,
  // a tie between a white and a green triangle that the tracers break differently. An odd width
  // moves the pixel centres off it.
  // Measured 55.4 dB: a few ties on other edges remain.
  expect_all_agree(from_config("cornellbox-mirror.toml", 161, 120), 161, 120, 52.0);
}

// The OQ method on the same Whitted rays, frame after frame.
TEST(WhittedAccuracy, OqMethodDefaultRoom) {
  expect_all_agree(default_room_case(), 128, 96, 130.0, {"oq"}, 2);  // measured 139.1
}

TEST(WhittedAccuracy, OqMethodCornellBoxSphere) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Sphere.obj"));
  expect_all_agree(from_config("cornellbox-sphere.toml", 160, 120), 160, 120, 125.0, {"oq"}, 2);  // measured 133.2
}

}  // namespace
}  // namespace oqbench
