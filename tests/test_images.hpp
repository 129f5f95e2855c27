#pragma once
// Writes an image for a person to look at, for the tests that draw one when $OQ_TEST_IMAGE_DIR is
// set: a PFM file (linear float RGB, the bottom row first, as the format stores it), which needs no
// image library. The tests link none; oqbench writes its PNG and EXR files in bench/image_output.
#include "renderer/core/rgb_image.hpp"

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace oqbench::test {

// Writes `base`.pfm; throws std::runtime_error naming the file on failure.
inline void write_pfm(const RgbImage& image, const std::filesystem::path& base) {
  const std::filesystem::path file = base.string() + ".pfm";
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << "PF\n" << image.width << ' ' << image.height << "\n-1.0\n";  // scale < 0: little-endian floats
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  for (int y = image.height - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(image.pixels.data() + std::size_t(y) * std::size_t(image.width)),
              std::streamsize(sizeof(glm::vec3)) * image.width);
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace oqbench::test
