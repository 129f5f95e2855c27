#pragma once
// Writes shaded frames through OpenImageIO: PNG (8-bit sRGB) and EXR (linear float).
#include "renderer/whitted/direct_shading.hpp"

#include <filesystem>

namespace oqbench {

// Writes `base`.png and `base`.exr; throws std::runtime_error naming the file on failure.
void write_image(const RgbImage& image, const std::filesystem::path& base);
// `left` and `right` next to each other (same height), 8 white pixels apart: method | ground truth.
RgbImage side_by_side(const RgbImage& left, const RgbImage& right);

}  // namespace oqbench
