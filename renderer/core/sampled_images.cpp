#include "renderer/core/sampled_images.hpp"

#include <stdexcept>

namespace oqbench {

namespace {
// Per pixel, the fraction of the active rays of every set for which `yes(set, ray)` holds;
// `empty` where no ray of the pixel is active.
template <typename Yes>
RgbImage fraction_image(std::span<const RayImage* const> rays, float empty, const Yes& yes) {
  RgbImage img;
  if (rays.empty()) return img;
  img.width = rays[0]->width;
  img.height = rays[0]->height;
  const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
  std::vector<std::uint32_t> active(n, 0), count(n, 0);
  for (std::size_t s = 0; s < rays.size(); ++s) {
    if (rays[s]->width != img.width || rays[s]->height != img.height)
      throw std::invalid_argument("sampled images: ray sets of different sizes");
    for (std::size_t i = 0; i < n; ++i)
      if (rays[s]->rays[i].active()) {
        ++active[i];
        count[i] += yes(s, i) ? 1u : 0u;
      }
  }
  img.pixels.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    img.pixels[i] = glm::vec3(active[i] ? float(double(count[i]) / double(active[i])) : empty);
  return img;
}

template <typename T>
std::vector<const T*> pointers(std::span<const T> v) {
  std::vector<const T*> out;
  for (const T& e : v) out.push_back(&e);
  return out;
}
}  // namespace

RgbImage ao_image(std::span<const RayImage* const> rays, std::span<const std::vector<std::uint8_t>* const> occluded) {
  if (occluded.size() != rays.size()) throw std::invalid_argument("ao_image: one answer set per ray set");
  return fraction_image(rays, 1.f, [&](std::size_t s, std::size_t i) { return (*occluded[s])[i] == 0; });
}

RgbImage diffuse_hit_image(std::span<const RayImage* const> rays, std::span<const std::vector<Hit>* const> hits) {
  if (hits.size() != rays.size()) throw std::invalid_argument("diffuse_hit_image: one answer set per ray set");
  return fraction_image(rays, 0.f, [&](std::size_t s, std::size_t i) { return (*hits[s])[i].hit(); });
}

RgbImage ao_image(std::span<const RayImage> rays, std::span<const std::vector<std::uint8_t>> occluded) {
  return ao_image(pointers(rays), pointers(occluded));
}

RgbImage diffuse_hit_image(std::span<const RayImage> rays, std::span<const std::vector<Hit>> hits) {
  return diffuse_hit_image(pointers(rays), pointers(hits));
}

}  // namespace oqbench
