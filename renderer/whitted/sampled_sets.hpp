#pragma once
// The ao and diffuse sets of a frame's ray tree (renderer/core/sampled_rays.hpp): from the hits of
// its primary set, one set per sample index, of one layer (one ray per pixel), bounce 0. AO sets
// are any-hit up to the radius; diffuse sets closest-hit and unbounded. Each pixel's eye is its
// primary ray's origin (the camera's, or a test ray's), so the normal is flipped towards it.
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/core/sampled_rays.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/whitted/ray_tree.hpp"

#include <cstddef>
#include <vector>

namespace oqbench {

// Appends `params.ao_samples` ao sets, then `params.diffuse_samples` diffuse sets, from `feed`'s
// answers on the tree's primary set (bounce 0). `offset_scale`: the secondary-ray offset rule's
// factor (render.ray_offset_scale).
void add_sampled_sets(RayTree& tree, const Scene& scene, const RayTreeResults& feed, const SampledRayParams& params,
                      float offset_scale);

// The indices of the tree's sets of a sampled type, in sample order.
std::vector<std::size_t> sampled_sets(const RayTree& tree, RayType type);

// Casts every ao and diffuse set of `tree` with `caster` into `results` (what a tree grown with
// setup answers lacks).
void trace_sampled_sets(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree, RayTreeResults& results);

// The AO image (type ao) or the diffuse-hit image (type diffuse) of `results` on the tree's sets
// of that type (renderer/core/sampled_images.hpp); an empty image when the tree has none.
RgbImage sampled_image(const RayTree& tree, const RayTreeResults& results, RayType type);

// Both images of one method's (or truth's) answers on a tree, made once and read by type.
struct SampledImages {
  RgbImage ao, diffuse;
  const RgbImage& of(RayType type) const { return type == RayType::ao ? ao : diffuse; }
};
SampledImages sampled_images(const RayTree& tree, const RayTreeResults& results);

}  // namespace oqbench
