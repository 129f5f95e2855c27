#include "evaluation/side_by_side.hpp"

#include <algorithm>
#include <cstddef>

namespace oqbench {

RgbImage side_by_side(const RgbImage& left, const RgbImage& right) {
  constexpr int gap = 8;
  RgbImage out;
  out.width = left.width + gap + right.width;
  out.height = std::max(left.height, right.height);
  out.pixels.assign(std::size_t(out.width) * std::size_t(out.height), glm::vec3(1.f));
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < left.width && y < left.height; ++x)
      out.pixels[std::size_t(y) * out.width + x] = left.pixels[std::size_t(y) * left.width + x];
    for (int x = 0; x < right.width && y < right.height; ++x)
      out.pixels[std::size_t(y) * out.width + left.width + gap + x] = right.pixels[std::size_t(y) * right.width + x];
  }
  return out;
}

}  // namespace oqbench
