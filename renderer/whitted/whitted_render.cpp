#include "renderer/whitted/whitted_render.hpp"

#include <algorithm>

namespace oqbench {

RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const PinholeCamera& camera,
                       RayTreeResults* setup_results) {
  return tracer.trace(setup, camera, tracer.begin(camera), setup_results);
}

RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const RayImage& rays,
                       RayTreeResults* setup_results) {
  const PinholeCamera unused(CameraPose{}, std::max(rays.width, 1), std::max(rays.height, 1));  // no camera set
  return tracer.trace(setup, unused, tracer.begin(rays), setup_results);
}

RayTreeResults trace_tree(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree,
                          std::vector<FrameStats>* stats) {
  RayTreeResults r;
  r.resize_for(tree);
  if (stats) stats->assign(tree.sets.size(), FrameStats{});
  for (std::size_t i = 0; i < tree.sets.size(); ++i) {
    FrameStats ignored;
    trace_set(caster, camera, tree, i, r, stats ? (*stats)[i] : ignored);
  }
  return r;
}

RgbImage render_whitted(RayCaster& caster, const WhittedTracer& tracer, const PinholeCamera& camera) {
  RayTreeResults own;
  const RayTree tree = trace_ray_tree(caster, tracer, camera, &own);
  return tracer.composite(tree, own);
}

}  // namespace oqbench
