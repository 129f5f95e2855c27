#pragma once
// The set of rays one cast belongs to: its ray type, its bounce level and its sample index. Every trace_closest /
// trace_occluded call names it (RayCaster), so a method that keeps state per set of rays (the OQ
// method keeps one query-pair hierarchy per set, across frames) needs no selection side channel.
#include "renderer/core/ray_type.hpp"

#include <compare>

namespace oqbench {

struct RaySet {
  RayType type = RayType::shadow;
  // 0 = rays leaving the primary hits (shadow rays of the primary surface, the first reflection
  // and refraction rays); k = rays leaving the hits of bounce k - 1's reflection/refraction rays.
  int bounce = 0;
  // The sample index of an ao or diffuse set (renderer/core/sampled_rays.hpp: one set per sample,
  // all of bounce 0); 0 for every other type.
  int sample = 0;
  auto operator<=>(const RaySet&) const = default;
};

}  // namespace oqbench
