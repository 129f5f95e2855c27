#include "renderer/whitted/whitted_render.hpp"

#include <algorithm>

namespace oq {

namespace {

void grow(RayCaster& setup, const WhittedTracer& tracer, const PinholeCamera& camera, RayTree& tree,
          RayTreeResults* setup_results) {
  RayTreeResults own;
  RayTreeResults& feed = setup_results ? *setup_results : own;
  feed = RayTreeResults{};
  std::size_t done = 0;            // sets answered so far
  for (int level = 0;; ++level) {  // hit levels: answer the rays that find them, then grow
    FrameStats ignored;
    for (; done < tree.sets.size(); ++done)
      if (!tree.sets[done].occlusion()) trace_set(setup, camera, tree, done, feed, ignored);
    const int shadow = tracer.add_shadow_set(tree, level, feed);
    if (shadow >= 0 && setup_results) trace_set(setup, camera, tree, std::size_t(shadow), feed, ignored);
    done = tree.sets.size();
    if (tracer.add_next_bounce(tree, level, feed) == 0) break;
  }
  feed.resize_for(tree);
}

}  // namespace

RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const PinholeCamera& camera,
                       RayTreeResults* setup_results) {
  RayTree tree = tracer.begin(camera);
  grow(setup, tracer, camera, tree, setup_results);
  return tree;
}

RayTree trace_ray_tree(RayCaster& setup, const WhittedTracer& tracer, const RayImage& rays,
                       RayTreeResults* setup_results) {
  RayTree tree = tracer.begin(rays);
  const PinholeCamera unused(CameraPose{}, std::max(rays.width, 1), std::max(rays.height, 1));  // no camera set
  grow(setup, tracer, unused, tree, setup_results);
  return tree;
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

}  // namespace oq
