#pragma once
// What a run casts, worked out from its config and its loaded scene before any method is built: a
// pure function (no GL, no files, nothing printed), so that it is tested on its own.
#include "bench/config.hpp"
#include "bench/reconstruction.hpp"
#include "renderer/camera/camera_path.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/plan/ray_plan.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace oqbench {

struct Resolution {
  int width = 0, height = 0;
  bool operator==(const Resolution&) const = default;
};

// The resolution a run casts at: render.resolution_scale of [render] width x height, rounded, at
// least 1 x 1.
Resolution cast_resolution(const RenderConfig& render);

struct RunSetup {
  Scene scene;
  SceneStats stats;
  glm::vec3 light{0.f};                    // [scene] light, or the scene's (bench/scene_source.hpp)
  std::shared_ptr<const CameraPath> path;  // [camera], its open keys from the scene's own view
  Resolution cast;                         // cast_resolution
  Resolution full;                         // [render] width x height
  Reconstruction reconstruction = Reconstruction::Bilinear;
  std::vector<OpticalProperties> optics;  // the MTL mapping, then [shading.materials]
  RayPlan plan;                           // run.ray_types against what the scene can produce
  WhittedParams tracer;                   // the run's ray tree: the plan's types and depth, [shading]
  // The reference's ray tree when it is not the run's (RunConfig::deep_reference: an approximate
  // [render] or [shading] setting, or a scene whose mirrors and glass reach deeper): exact
  // offsets, full resolution, run.reference_depth bounces, min_throughput 0, refraction at back
  // faces too.
  std::optional<WhittedParams> reference;
  bool frame_path = false;  // run.frame_path

  int frames() const { return path->frames(); }
};

// Throws InputError (naming the key) for what only the scene makes wrong: a camera view key left
// to the scene's own view, a material name of [shading.materials], a light out of range.
RunSetup make_run_setup(const BenchConfig& config, Scene scene, const SceneStats& stats);

}  // namespace oqbench
