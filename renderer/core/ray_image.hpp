#pragma once
// One ray per pixel, row-major (index y * width + x), as secondary rays are handed to every method.
#include "renderer/core/ray.hpp"

#include <cstddef>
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

}  // namespace oqbench
