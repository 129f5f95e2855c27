#pragma once
// Accuracy against the ground truth, frame by frame.
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/rgb_image.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace oqbench {

// Two hits agree when both miss, both hit the same triangle, or both hit at the same distance
// (|ta - tb| <= kTieTolerance * max(ta, tb)): a tie between coplanar duplicate or overlapping
// triangles (Sibenik has hundreds) or on a shared edge, where "the" triangle is not defined.
inline constexpr float kTieTolerance = 1e-5f;
bool same_hit(const Hit& a, const Hit& b);
// Fraction of rays whose hits agree as in same_hit (1 when there are no rays).
double hit_agreement(std::span<const Hit> a, std::span<const Hit> b);
// Fraction of rays with exactly the same triangle id (or both missing): ties count as disagreement.
double triangle_agreement(std::span<const Hit> a, std::span<const Hit> b);
// The same over the active rays of `rays` only (every ray when `all_active`, e.g. camera rays).
double hit_agreement(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active);
double triangle_agreement(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active);
// Fraction of active rays of `rays` whose occlusion agrees (1 when none is active).
double shadow_agreement(const RayImage& rays, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b);
// What went wrong on the closest-hit rays of a set (the active rays of `rays`; every ray when
// `all_active`), `a` against the reference `b`:
struct HitErrors {
  std::uint64_t wrong_hits = 0;  // hit/miss differs, or another triangle beyond ties (!same_hit)
  std::uint64_t both_hit = 0;    // rays both hit (the t errors are over these)
  double t_rel_err_max = 0.0;    // max |ta - tb| / tb over those (0 when none)
  double t_rel_err_mean = 0.0;   // mean of the same
};
HitErrors hit_errors(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active);
// What went wrong on the active shadow rays of `rays`, `a` against the reference `b` (1 =
// occluded), as fractions of the active rays (0 when none is active):
struct ShadowErrors {
  double false_occlusion = 0.0;  // occluded in `a`, not in `b`: shadow acne, lost light
  double false_light = 0.0;      // not occluded in `a`, occluded in `b`: light leaking through
};
ShadowErrors shadow_errors(const RayImage& rays, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b);
// Per-pixel lit decisions against a reference's at another resolution: each reference pixel takes
// the nearest of `lit` (lit_width x lit_height); over the pixels where `reference_primary` has a
// hit, the fractions shadowed where the reference is lit (false_occlusion) and lit where it is
// shadowed (false_light).
ShadowErrors lit_errors(std::span<const std::uint8_t> lit, int lit_width, int lit_height,
                        std::span<const std::uint8_t> reference_lit, std::span<const Hit> reference_primary,
                        int reference_width, int reference_height);
// Per pixel: 1 where the light reaches the surface (an active shadow ray that is not occluded),
// else 0 (occluded, no surface, or a surface facing away from the light: make_shadow_rays' rule).
std::vector<std::uint8_t> lit_pixels(const RayImage& shadow_rays, std::span<const std::uint8_t> occluded);
// Fraction of the pixels with a surface for either side (an active ray of `rays`, or a hit of
// `reference_primary`) whose lit decisions agree: lit_pixels(rays, occluded) against
// `reference_lit` (1 when no pixel has a surface). Compares direct-light decisions where the
// shadow rays differ (e.g. the frame path's GPU-built rays against truth's from its exact hits).
double lit_agreement(const RayImage& rays, std::span<const std::uint8_t> occluded,
                     std::span<const std::uint8_t> reference_lit, std::span<const Hit> reference_primary);
// Root mean square error over all pixels and channels (values in [0, 1]).
double rmse(const RgbImage& a, const RgbImage& b);
// Peak signal-to-noise ratio for peak 1: 20 log10(1 / rmse); +inf for identical images.
double psnr_db(double rmse);

}  // namespace oqbench
