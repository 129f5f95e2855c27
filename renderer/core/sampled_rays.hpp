#pragma once
// Aila and Laine's ambient-occlusion and diffuse rays from the primary hits: for each sample index
// a full-screen RayImage, one ray per pixel (the sample's direction from hemisphere_samples.hpp),
// so that every method casts the same rays, set by set, as it casts a bounce of reflection rays.
// AO rays are any-hit up to a radius (cast with trace_occluded); diffuse rays closest-hit and
// unbounded (trace_closest). Both leave the surface on the viewer's side, offset by the rule of
// secondary_rays.hpp.
#include "renderer/core/hemisphere_samples.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>

namespace oqbench {

// What a run samples ([render] ao_samples, ao_radius, diffuse_samples, sample_seed,
// sample_rotation): how many sets of each type, the AO rays' reach, and how the directions are
// drawn. A count of 0 casts no rays of the type.
struct SampledRayParams {
  int ao_samples = 0;
  int diffuse_samples = 0;
  float ao_radius = 0.f;  // scene units: an AO ray's tfar
  SampleSpec spec;
  int samples(bool ao) const { return ao ? ao_samples : diffuse_samples; }
};

// The ray of sample `sample` from one primary hit seen from `eye`: origin offset along the
// geometric normal flipped towards the viewer, direction sampled about that normal, tnear = 0,
// tfar = `tfar` (the AO radius, or kInfinity for a diffuse ray). Ray::inactive() for a miss and a
// hit on a degenerate triangle (no normal).
Ray sampled_ray(const Scene& scene, const Hit& hit, const glm::vec3& eye, int sample, std::uint64_t pixel,
                const SampleSpec& spec, float tfar, float scene_diagonal, float offset_scale = 1.f);

// Sample `sample` of every pixel (pixel index = y * width + x, the RayImage's order).
RayImage make_sampled_rays(const Scene& scene, std::span<const Hit> primary, int width, int height,
                           const glm::vec3& eye, int sample, const SampleSpec& spec, float tfar,
                           float offset_scale = 1.f);

}  // namespace oqbench
