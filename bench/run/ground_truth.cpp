#include "bench/run/ground_truth.hpp"

#include "evaluation/metrics.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "renderer/whitted/sampled_sets.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <span>

namespace oqbench {

namespace {
bool same_pose(const CameraPose& a, const CameraPose& b) {
  return a.position == b.position && a.forward == b.forward && a.up == b.up && a.fov_y_deg == b.fov_y_deg;
}
}  // namespace

GroundTruth::GroundTruth(RayCaster& truth, const RunSetup& setup, const WhittedTracer& tracer,
                         const WhittedTracer* reference_tracer)
    : truth_(&truth), setup_(setup), tracer_(tracer), reference_tracer_(reference_tracer) {}

void GroundTruth::update(const PinholeCamera& camera, const RayTree& tree) {
  if (truth_frame_.valid && same_pose(camera.pose(), truth_frame_.pose)) return;
  truth_frame_.res = trace_tree(*truth_, camera, tree);
  shade(truth_frame_, tracer_, camera, tree);
  if (!reference_tracer_) return;
  // The reference: truth builds and casts its own exact, deep rays at the full resolution.
  const PinholeCamera full(camera.pose(), setup_.full.width, setup_.full.height);
  const RayTree reference_tree = trace_ray_tree(*truth_, *reference_tracer_, full, &reference_frame_.res);
  trace_sampled_sets(*truth_, full, reference_tree, reference_frame_.res);
  shade(reference_frame_, *reference_tracer_, full, reference_tree);
}

void GroundTruth::shade(TruthFrame& t, const WhittedTracer& tracer, const PinholeCamera& camera, const RayTree& tree) {
  t.image = tracer.composite(tree, t.res);
  const std::optional<std::size_t> primary_set = tree.find(RayType::primary, 0);
  t.primary = t.res.hits[*primary_set];
  t.sampled = sampled_images(tree, t.res);
  // Direct light with shadows only (what the OQ method's frame path renders) and the lit decisions;
  // when the plan casts no shadow rays the ground truth casts its own, by the same rule.
  const std::optional<std::size_t> shadow0 = tree.find(RayType::shadow, 0);
  if (setup_.frame_path || shadow0) {
    RayImage own_shadows;
    std::vector<std::uint8_t> own_occluded;
    if (!shadow0) {
      own_shadows = make_shadow_rays(setup_.scene, t.primary, camera.width(), camera.height(), camera.origin(),
                                     setup_.light, tracer.params().ray_offset_scale);
      own_occluded.assign(own_shadows.rays.size(), 0);
      FrameStats ignored;
      truth_->trace_occluded(RaySet{RayType::shadow, 0}, own_shadows, own_occluded, ignored);
    }
    const RayImage& shadow_rays = shadow0 ? tree.sets[*shadow0].rays : own_shadows;
    const std::span<const std::uint8_t> occluded =
        shadow0 ? std::span<const std::uint8_t>(t.res.occluded[*shadow0]) : std::span<const std::uint8_t>(own_occluded);
    t.direct = shade_direct(setup_.scene, camera, setup_.light, t.primary, &shadow_rays, occluded, tracer.params());
    t.lit = lit_pixels(shadow_rays, occluded);
  }
  t.valid = true;
  t.pose = camera.pose();
}

}  // namespace oqbench
