#pragma once
// The images of the AO and diffuse rays (sampled_rays.hpp), one ray set per sample index: per
// pixel, over the samples whose ray is active, the unoccluded fraction of its AO rays (1: nothing
// within the radius; the AO image) and the fraction of its diffuse rays that hit something (the
// diffuse-hit image). A pixel with no active ray (its primary ray missed, or hit a degenerate
// triangle) is 1 in the AO image, as open sky would be, and 0 in the diffuse-hit image. Grey,
// in all three channels, so that the metrics of RgbImage (rmse, psnr_db) apply.
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/rgb_image.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace oqbench {

// `occluded[s]`: the answers of trace_occluded on `rays[s]` (1 = occluded), every set of one size.
// The forms with pointers read the sets where they lie (a frame's ray tree).
RgbImage ao_image(std::span<const RayImage* const> rays, std::span<const std::vector<std::uint8_t>* const> occluded);
RgbImage diffuse_hit_image(std::span<const RayImage* const> rays, std::span<const std::vector<Hit>* const> hits);
RgbImage ao_image(std::span<const RayImage> rays, std::span<const std::vector<std::uint8_t>> occluded);
// `hits[s]`: the answers of trace_closest on `rays[s]`.
RgbImage diffuse_hit_image(std::span<const RayImage> rays, std::span<const std::vector<Hit>> hits);

}  // namespace oqbench
