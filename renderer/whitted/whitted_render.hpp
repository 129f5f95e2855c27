#pragma once
// Driving the Whitted tracer with RayCasters: the shared rays of a frame (from a setup caster's
// hits, untimed, as the harness does it), every method answering those same rays, or one method
// rendering alone on its own rays.
#include "renderer/whitted/ray_tree.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <vector>

namespace oqbench {

// The frame's ray tree from the camera (WhittedTracer::trace: one bounce at a time, `setup`
// answers the closest-hit sets whose hits are at a level, and those hits give that level's
// shadow, reflection and refraction rays). When `setup_results` is given it receives every answer
// of `setup`, shadow occlusion included (its own image is then tracer.composite(tree,
// *setup_results)); otherwise shadow sets are not cast by `setup`.
RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const PinholeCamera& camera,
                       RayTreeResults* setup_results = nullptr);
// The same from arbitrary bounce-0 rays (cast with trace_closest), e.g. single test rays.
RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const RayImage& rays,
                       RayTreeResults* setup_results = nullptr);

// `caster`'s answers on every set of `tree` (the shared rays), one call per set; `stats` (if given)
// receives one FrameStats per set.
RayTreeResults trace_tree(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree,
                          std::vector<FrameStats>* stats = nullptr);

// `caster`'s own Whitted image: its own hits feed its own next bounces.
RgbImage render_whitted(RayCaster& caster, const WhittedTracer& tracer, const PinholeCamera& camera);

}  // namespace oqbench
