#pragma once
// Accuracy against the ground truth, frame by frame.
#include "bench/shading.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"

#include <cstdint>
#include <span>

namespace oq {

// Fraction of rays whose hit/miss and triangle agree (1 when there are no rays).
double hit_agreement(std::span<const Hit> a, std::span<const Hit> b);
// Fraction of active rays of `rays` whose occlusion agrees (1 when none is active).
double shadow_agreement(const RayImage& rays, std::span<const std::uint8_t> a,
                        std::span<const std::uint8_t> b);
// Root mean square error over all pixels and channels (values in [0, 1]).
double rmse(const RgbImage& a, const RgbImage& b);
// Peak signal-to-noise ratio for peak 1: 20 log10(1 / rmse); +inf for identical images.
double psnr_db(double rmse);

}  // namespace oq
