#pragma once
// Where a method went wrong, as a picture (run.images): every ray of a frame's ray tree whose answer
// differs from truth's (closest hit: !same_hit; shadow ray: occlusion) counts at its pixel, and the
// count is drawn as a heat map (1 wrong ray red, 2 orange, 3 or more yellow) over truth's image
// dimmed to grey, so that the errors can be found in the scene.
#include "renderer/core/rgb_image.hpp"
#include "renderer/whitted/ray_tree.hpp"

#include <cstdint>
#include <vector>

namespace oqbench {

// Wrong rays per pixel (tree.pixels() entries) of `method` against `truth` on `tree`.
std::vector<std::uint32_t> wrong_rays_per_pixel(const RayTree& tree, const RayTreeResults& method,
                                                const RayTreeResults& truth);
// The heat map of `wrong` (one count per pixel of `background`) over `background` in grey.
RgbImage error_heat_map(const std::vector<std::uint32_t>& wrong, const RgbImage& background);

}  // namespace oqbench
