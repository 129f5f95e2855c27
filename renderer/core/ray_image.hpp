#pragma once
// One ray per pixel, row-major (index y * width + x), as secondary rays are handed to every method.
#include "renderer/core/ray.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace oqbench {

struct RayImage {
  int width = 0;
  int height = 0;
  std::vector<Ray> rays;  // width * height; inactive rays are skipped

  RayImage() = default;
  RayImage(int w, int h) : width(w), height(h), rays(std::size_t(w) * std::size_t(h), Ray::inactive()) {}
  const Ray& at(int x, int y) const { return rays[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  std::size_t active_count() const {
    std::size_t n = 0;
    for (const Ray& r : rays) n += r.active() ? 1 : 0;
    return n;
  }
};

// The casters' check of their spans: throws std::invalid_argument "<caster>: <what> span does not
// match the image size" unless `got` is one element per pixel of a width x height image.
inline void require_image_span(const char* caster, std::size_t got, int width, int height, const char* what) {
  if (width < 0 || height < 0 || got != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument(std::string(caster) + ": " + what + " span does not match the image size");
}

}  // namespace oqbench
