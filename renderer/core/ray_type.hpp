#pragma once
// The kinds of rays a frame casts, and their names in configs, frames.csv and run.json.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

enum class RayType { primary, shadow, reflection, refraction };
inline constexpr std::array<RayType, 4> kAllRayTypes = {RayType::primary, RayType::shadow, RayType::reflection,
                                                        RayType::refraction};
std::string_view ray_type_name(RayType type);
std::optional<RayType> ray_type_from_name(std::string_view name);
// "primary", "shadow", "reflection", "refraction".
std::vector<std::string> ray_type_names();

}  // namespace oqbench
