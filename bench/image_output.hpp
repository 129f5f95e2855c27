#pragma once
// Writes shaded frames through OpenImageIO: PNG (8-bit sRGB) and EXR (linear float).
#include "bench/reconstruction.hpp"
#include "renderer/whitted/direct_shading.hpp"

#include <filesystem>

namespace oqbench {

// Writes `base`.png and `base`.exr; throws std::runtime_error naming the file on failure.
void write_image(const RgbImage& image, const std::filesystem::path& base);

// `image` resampled to width x height (OpenImageIO's ImageBufAlgo::resample, the image windows
// mapped onto each other): nearest pixel, or bilinear. The image itself when the sizes are equal.
RgbImage resample_image(const RgbImage& image, int width, int height, Reconstruction how);

}  // namespace oqbench
