#include "evaluation/error_image.hpp"

#include "evaluation/metrics.hpp"

#include <stdexcept>

namespace oqbench {

std::vector<std::uint32_t> wrong_rays_per_pixel(const RayTree& tree, const RayTreeResults& method,
                                                const RayTreeResults& truth) {
  const std::size_t P = tree.pixels();
  std::vector<std::uint32_t> wrong(P, 0);
  for (std::size_t s = 0; s < tree.sets.size(); ++s) {
    const RayTreeSet& set = tree.sets[s];
    for (std::size_t i = 0; i < set.rays.rays.size(); ++i) {
      if (!set.camera && !set.rays.rays[i].active()) continue;
      const bool bad = set.occlusion() ? (method.occluded.at(s).at(i) != 0) != (truth.occluded.at(s).at(i) != 0)
                                       : !same_hit(method.hits.at(s).at(i), truth.hits.at(s).at(i));
      wrong[i % P] += bad ? 1u : 0u;
    }
  }
  return wrong;
}

RgbImage error_heat_map(const std::vector<std::uint32_t>& wrong, const RgbImage& background) {
  if (wrong.size() != background.pixels.size()) throw std::logic_error("error_heat_map: sizes differ");
  RgbImage out = background;
  for (std::size_t i = 0; i < wrong.size(); ++i) {
    const glm::vec3 c = background.pixels[i];
    const float grey = 0.3f * (0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b);
    const std::uint32_t n = wrong[i];
    out.pixels[i] = n == 0   ? glm::vec3(grey)
                    : n == 1 ? glm::vec3(1.f, 0.f, 0.f)
                    : n == 2 ? glm::vec3(1.f, 0.5f, 0.f)
                             : glm::vec3(1.f, 1.f, 0.f);
  }
  return out;
}

}  // namespace oqbench
