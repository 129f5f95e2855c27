#pragma once
// An RGB image in linear values [0, 1] (the OQ method's 8-bit frame is read into it as byte / 255):
// the one image type of shading, comparison and image output.
#include <glm/glm.hpp>

#include <vector>

namespace oqbench {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<glm::vec3> pixels;  // linear RGB, row-major, y = 0 the top row
};

}  // namespace oqbench
