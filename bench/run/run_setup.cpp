#include "bench/run/run_setup.hpp"

#include "bench/camera_build.hpp"
#include "bench/scene_source.hpp"
#include "bench/whitted_config.hpp"

#include <algorithm>
#include <cmath>

namespace oqbench {

namespace {

SampleCounts sample_counts(const RenderConfig& render) { return {render.ao_samples, render.diffuse_samples}; }

// The reference's parameters: exact, and with deep_reference, as deep as the scene's mirrors and
// glass go at run.reference_depth (whatever the run's render.max_depth: at 0 the run casts no
// reflection or refraction, and its reference must still show them, so that the loss is measured).
WhittedParams exact_params(const BenchConfig& config, const RunSetup& s) {
  WhittedParams exact = s.tracer;
  exact.ray_offset_scale = 1.f;
  exact.refract_exits = true;
  // A converged reference is drawn the default way (rotated, the default seed), so that every point
  // of a sweep over the sampling keys is judged against the same image.
  if (const int n = config.run.reference_samples; n > 0) {
    if (exact.sampled.ao_samples > 0) exact.sampled.ao_samples = n;
    if (exact.sampled.diffuse_samples > 0) exact.sampled.diffuse_samples = n;
    exact.sampled.spec = SampleSpec{};
  }
  if (!config.run.deep_reference) return exact;
  const RayPlan deep =
      make_ray_plan(s.scene, s.optics, s.light, config.run.ray_types, false,
                    std::max(config.render.max_depth, config.run.reference_depth), sample_counts(config.render));
  exact.reflection = deep.runs(RayType::reflection);
  exact.refraction = deep.runs(RayType::refraction);
  if (exact.reflection || exact.refraction) {
    exact.max_depth = std::max(exact.max_depth, config.run.reference_depth);
    exact.min_throughput = 0.f;
  }
  return exact;
}

// The ao and diffuse sets the plan casts, and how they are drawn.
SampledRayParams sampled_params(const RenderConfig& render, const RayPlan& plan, const Scene& scene) {
  SampledRayParams p;
  p.ao_samples = plan.at(RayType::ao).samples;
  p.diffuse_samples = plan.at(RayType::diffuse).samples;
  p.ao_radius = render.ao_radius ? float(*render.ao_radius) : 0.1f * scene.bounds().diagonal();
  p.spec.seed = render.sample_seed;
  p.spec.rotate = render.sample_rotation;
  return p;
}

bool same_rays(const WhittedParams& a, const WhittedParams& b) {
  return a.ray_offset_scale == b.ray_offset_scale && a.max_depth == b.max_depth &&
         a.min_throughput == b.min_throughput && a.refract_exits == b.refract_exits && a.reflection == b.reflection &&
         a.refraction == b.refraction && a.sampled.ao_samples == b.sampled.ao_samples &&
         a.sampled.diffuse_samples == b.sampled.diffuse_samples && a.sampled.spec.seed == b.sampled.spec.seed &&
         a.sampled.spec.rotate == b.sampled.spec.rotate;
}

}  // namespace

Resolution cast_resolution(const RenderConfig& render) {
  const double s = render.resolution_scale;
  return {std::max(1, int(std::lround(render.width * s))), std::max(1, int(std::lround(render.height * s)))};
}

RunSetup make_run_setup(const BenchConfig& config, Scene scene, const SceneStats& stats) {
  RunSetup s;
  s.scene = std::move(scene);
  s.stats = stats;
  s.light = scene_light(config.scene, s.scene);
  check_light_range(s.light, config_location(config.file, config.positions.get(), "scene.light"));
  s.path = make_camera_path(config.camera, default_pose(config.scene, s.scene));
  s.full = {config.render.width, config.render.height};
  s.cast = cast_resolution(config.render);
  s.reconstruction = config.render.reconstruction;
  s.frame_path = config.run.frame_path;
  check_shading_materials(config.shading, s.scene);
  s.optics = scene_optics(s.scene, config.shading);
  s.plan = make_ray_plan(s.scene, s.optics, s.light, config.run.ray_types, config.run.ray_types_explicit,
                         config.render.max_depth, sample_counts(config.render));
  s.tracer = whitted_params(s.plan, config.shading, config.render.ray_offset_scale);
  s.tracer.sampled = sampled_params(config.render, s.plan, s.scene);
  const WhittedParams exact = exact_params(config, s);
  if (s.cast != s.full || !same_rays(s.tracer, exact)) s.reference = exact;
  return s;
}

}  // namespace oqbench
