// A run's set-up without GL or files (bench/run/run_setup.hpp): the scene's light and camera path,
// the cast and full resolutions, the ray plan, the run's and the reference's tracer parameters,
// and the errors only the scene can show.
#include "bench/run/run_setup.hpp"
#include "bench/config.hpp"
#include "bench/scene_source.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace oqbench {
namespace {

RunSetup setup_of(std::vector<std::string> overrides) {
  overrides.push_back("scene.object_triangles=500");
  const BenchConfig config = default_config(overrides);
  SceneStats stats;
  Scene scene = load_scene(config.scene, &stats);
  return make_run_setup(config, std::move(scene), stats);
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    setup_of(overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunSetup, TheDefaultRoom) {
  const RunSetup s = setup_of({"render.width=64", "render.height=48", "camera.frames=3"});
  EXPECT_EQ(s.scene.name, "default-room");
  EXPECT_EQ(s.stats.triangles, s.scene.triangle_count());
  EXPECT_EQ(s.light, default_room_light());
  EXPECT_EQ(s.frames(), 3);
  EXPECT_EQ(s.path->at(2).position, default_room_camera().position);  // the scene's own view
  EXPECT_EQ(s.cast, (Resolution{64, 48}));
  EXPECT_EQ(s.full, (Resolution{64, 48}));
  EXPECT_EQ(s.optics.size(), s.scene.materials.size());
  for (RayType t : kAllRayTypes) EXPECT_EQ(s.plan.runs(t), !is_sampled(t)) << ray_type_name(t);
  // AO and diffuse rays only when run.ray_types names them: the default run's cost stays.
  EXPECT_EQ(s.plan.at(RayType::ao).reason, "not in run.ray_types (the scene could produce it: camera)");
  EXPECT_EQ(s.tracer.sampled.ao_samples, 0);
  EXPECT_EQ(s.tracer.max_depth, 3);
  EXPECT_TRUE(s.tracer.shadows && s.tracer.reflection && s.tracer.refraction);
  EXPECT_FALSE(s.frame_path);
  // Mirror and glass reach deeper than max_depth 3: the reference is its own, 8 bounces deep.
  ASSERT_TRUE(s.reference.has_value());
  EXPECT_EQ(s.reference->max_depth, 8);
  EXPECT_EQ(s.reference->min_throughput, 0.f);
}

TEST(RunSetup, TheReferenceIsTheRunsOwnRaysWhenTheyAreExact) {
  const RunSetup exact = setup_of({"run.deep_reference=false"});
  EXPECT_FALSE(exact.reference.has_value());
  // Only primary and shadow rays asked for: nothing of the scene reaches deeper.
  EXPECT_FALSE(setup_of({"run.ray_types=[\"primary\",\"shadow\"]"}).reference.has_value());
  const RunSetup offset = setup_of({"run.deep_reference=false", "render.ray_offset_scale=0.5"});
  ASSERT_TRUE(offset.reference.has_value());
  EXPECT_EQ(offset.tracer.ray_offset_scale, 0.5f);
  EXPECT_EQ(offset.reference->ray_offset_scale, 1.f);
  const RunSetup front = setup_of({"run.deep_reference=false", "shading.refraction=\"front_only\""});
  ASSERT_TRUE(front.reference.has_value());
  EXPECT_FALSE(front.tracer.refract_exits);
  EXPECT_TRUE(front.reference->refract_exits);
}

TEST(RunSetup, AScaledResolutionCastsFewerRaysAgainstAFullReference) {
  const RunSetup s = setup_of({"render.width=101", "render.height=50", "render.resolution_scale=0.5",
                               "render.reconstruction=\"nearest\"", "run.deep_reference=false"});
  EXPECT_EQ(s.full, (Resolution{101, 50}));
  EXPECT_EQ(s.cast, (Resolution{51, 25}));  // rounded, as cast_resolution says
  EXPECT_EQ(s.reconstruction, Reconstruction::Nearest);
  ASSERT_TRUE(s.reference.has_value());
  RenderConfig tiny;
  tiny.width = 3;
  tiny.height = 1;
  tiny.resolution_scale = 0.1;
  EXPECT_EQ(cast_resolution(tiny), (Resolution{1, 1}));
}

TEST(RunSetup, PlanFollowsRayTypesDepthAndFramePath) {
  const RunSetup s = setup_of({"run.ray_types=[\"primary\",\"reflection\"]", "render.max_depth=1",
                               "run.frame_path=true", "shading.min_throughput=0.25"});
  EXPECT_TRUE(s.plan.runs(RayType::reflection));
  EXPECT_FALSE(s.plan.runs(RayType::shadow));
  EXPECT_FALSE(s.tracer.shadows);
  EXPECT_FALSE(s.tracer.refraction);
  EXPECT_EQ(s.tracer.max_depth, 1);
  EXPECT_EQ(s.tracer.min_throughput, 0.25f);
  EXPECT_TRUE(s.frame_path);
  // A [shading.materials] override reaches the optics: the glass made opaque casts no refraction.
  const RunSetup opaque = setup_of({"shading.materials.glass.transmission=0", "shading.materials.glass.mirror=0"});
  EXPECT_FALSE(opaque.plan.runs(RayType::refraction));
}

TEST(RunSetup, SampledRaysFollowTheRenderKeys) {
  const RunSetup s = setup_of({"run.ray_types=[\"primary\",\"ao\",\"diffuse\"]", "render.ao_samples=5",
                               "render.diffuse_samples=3", "render.sample_seed=7", "render.sample_rotation=false"});
  EXPECT_EQ(s.tracer.sampled.ao_samples, 5);
  EXPECT_EQ(s.tracer.sampled.diffuse_samples, 3);
  EXPECT_EQ(s.tracer.sampled.spec.seed, 7u);
  EXPECT_FALSE(s.tracer.sampled.spec.rotate);
  EXPECT_FLOAT_EQ(s.tracer.sampled.ao_radius, 0.1f * s.scene.bounds().diagonal());  // unset: a tenth of it
  EXPECT_FALSE(s.tracer.shadows);
  const RunSetup r = setup_of({"run.ray_types=[\"ao\"]", "render.ao_radius=2.5"});
  EXPECT_EQ(r.tracer.sampled.ao_radius, 2.5f);
  EXPECT_EQ(r.tracer.sampled.diffuse_samples, 0);  // not asked for
  EXPECT_TRUE(r.plan.runs(RayType::ao));
  EXPECT_FALSE(r.plan.runs(RayType::primary));
  EXPECT_NE(error_of({"render.ao_radius=0"}).find("render.ao_radius: must be a positive number"), std::string::npos)
      << error_of({"render.ao_radius=0"});
  EXPECT_NE(error_of({"render.ao_samples=-1"}).find("render.ao_samples"), std::string::npos);
}

TEST(RunSetup, WhatOnlyTheSceneShowsNamesTheKey) {
  const std::string material = error_of({"shading.materials.marble.ior=1.5"});
  EXPECT_NE(material.find("shading.materials.marble: not a material of scene 'default-room' (its materials: "),
            std::string::npos)
      << material;
  EXPECT_NE(material.find("glass"), std::string::npos) << material;
  // far below the near plane of the room's own view, which the section leaves to the scene.
  const std::string far = error_of({"camera.far=0.000001"});
  EXPECT_NE(far.find("camera.far: must be greater than near = "), std::string::npos) << far;
  EXPECT_NE(far.find("(got 1e-06)"), std::string::npos) << far;
}

}  // namespace
}  // namespace oqbench
