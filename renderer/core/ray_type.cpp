#include "renderer/core/ray_type.hpp"

namespace oqbench {

namespace {
constexpr std::array<std::string_view, kAllRayTypes.size()> kNames = {"primary",    "shadow", "reflection",
                                                                      "refraction", "ao",     "diffuse"};
}  // namespace

std::string_view ray_type_name(RayType type) { return kNames[std::size_t(type)]; }

std::optional<RayType> ray_type_from_name(std::string_view name) {
  for (RayType t : kAllRayTypes)
    if (ray_type_name(t) == name) return t;
  return std::nullopt;
}

std::vector<std::string> ray_type_names() { return {kNames.begin(), kNames.end()}; }

}  // namespace oqbench
