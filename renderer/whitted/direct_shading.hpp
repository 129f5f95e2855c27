#pragma once
// Direct Phong shading of a frame from a method's primary hits and shadow results, done on the CPU
// the same way for every method, so that the colour error (rmse / PSNR) against the ground truth
// measures only what the method cast.
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/core/shading_params.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace oqbench {

// `shadow_rays` / `occluded` may be empty: then every point whose surface faces the light is lit.
RgbImage shade_direct(const Scene& scene, const PinholeCamera& camera, const glm::vec3& light,
                      std::span<const Hit> primary, const RayImage* shadow_rays, std::span<const std::uint8_t> occluded,
                      const ShadingParams& shading = {});

}  // namespace oqbench
