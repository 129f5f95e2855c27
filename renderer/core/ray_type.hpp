#pragma once
// The kinds of rays a frame casts, and their names in configs, frames.csv and run.json.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

// ao and diffuse: Aila and Laine's ambient-occlusion and diffuse rays, sampled from the primary hits
// (renderer/core/sampled_rays.hpp), one ray set per sample index.
enum class RayType { primary, shadow, reflection, refraction, ao, diffuse };
inline constexpr std::array<RayType, 6> kAllRayTypes = {RayType::primary,    RayType::shadow, RayType::reflection,
                                                        RayType::refraction, RayType::ao,     RayType::diffuse};
std::string_view ray_type_name(RayType type);
std::optional<RayType> ray_type_from_name(std::string_view name);
// "primary", "shadow", "reflection", "refraction", "ao", "diffuse".
std::vector<std::string> ray_type_names();
// Whether rays of the type are sampled over the hemisphere, one set per sample (ao, diffuse).
constexpr bool is_sampled(RayType type) { return type == RayType::ao || type == RayType::diffuse; }
// Whether rays of the type are any-hit (trace_occluded: shadow, ao) rather than closest-hit.
constexpr bool is_any_hit(RayType type) { return type == RayType::shadow || type == RayType::ao; }

}  // namespace oqbench
