#pragma once
// Two images next to each other, to compare by eye (run.images: method | ground truth).
#include "renderer/core/rgb_image.hpp"

namespace oqbench {

// `left` and `right` next to each other (same height), 8 white pixels apart: method | ground truth.
RgbImage side_by_side(const RgbImage& left, const RgbImage& right);

}  // namespace oqbench
