#pragma once
// The range of coordinates a run accepts: every scene vertex, camera position and light within
// +-kMaxCoordinate on each axis.
//
// Why a bound: Embree asserts (and Debian's build aborts) unless every active ray's origin and
// direction components are within +-FLT_LARGE = 1.844e18 (RayK::valid). Origins are surface points
// and camera positions; shadow directions are light - origin, up to twice the largest coordinate.
// 1e17 leaves those within range with an 18x margin (offsets included at ray_offset_scale 1); a
// ray that still falls outside (an extreme ray_offset_scale) is refused by the Embree tracers with
// an error rather than an abort (reference/embree_packet.hpp). The methods' accuracy is tested at
// scales from 1e-4 to 1e6 (docs/numerics.md); the bound is about what can run at all.
#include <glm/vec3.hpp>

#include <cmath>

namespace oqbench {

inline constexpr float kMaxCoordinate = 1e17f;

// The largest |component| of v (NaN if one is NaN).
inline float max_abs_coordinate(const glm::vec3& v) {
  const float m = std::fmax(std::fmax(std::fabs(v.x), std::fabs(v.y)), std::fabs(v.z));
  return std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z) ? NAN : m;
}

inline bool within_coordinate_range(const glm::vec3& v) { return max_abs_coordinate(v) <= kMaxCoordinate; }

}  // namespace oqbench
