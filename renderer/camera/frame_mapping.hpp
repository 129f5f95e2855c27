#pragma once
// A similarity transform from another program's scene frame into ours:
//   ours = scale * A * theirs + translate
// where A is a signed axis permutation (a rotation by multiples of 90 degrees, or a mirror).
// Directions are only permuted; lengths along the view (near, far) are scaled.
// Example: the Aila-Laine framework's scenes are Z-up, our OBJ files Y-up:
//   axes = {"x", "z", "-y"}  (our x = their x, our y = their z, our z = -their y; a rotation).
#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/core/pinhole_camera.hpp"

#include <glm/glm.hpp>

#include <array>
#include <string>
#include <string_view>

namespace oqbench {

class FrameMapping {
 public:
  FrameMapping() = default;  // identity
  // axes[i] names the source axis that becomes our axis i: "x", "y", "z" with an optional sign
  // ("-y", "+z"); each source axis exactly once. Throws InputError naming the bad element.
  FrameMapping(const std::array<std::string, 3>& axes, float scale, const glm::vec3& translate);

  // The Aila-Laine framework's Z-up frame to Y-up: axes {"x", "z", "-y"}.
  static FrameMapping z_up_to_y_up(float scale = 1.f, const glm::vec3& translate = glm::vec3(0.f));

  glm::vec3 point(const glm::vec3& p) const;
  glm::vec3 direction(const glm::vec3& d) const;
  float length(float l) const { return scale_ * l; }
  // The pose of a decoded view in our frame (fov unchanged, near/far scaled).
  CameraPose pose(const AilaLaineView& view) const;

  // +1 for a rotation, -1 for a mirror (which also flips the image left-right).
  int handedness() const;
  std::string describe() const;  // e.g. "ours = 100 * (x, z, -y) + (-1020, 0, 668)"

 private:
  std::array<int, 3> source_axis_{0, 1, 2};
  std::array<float, 3> sign_{1.f, 1.f, 1.f};
  float scale_ = 1.f;
  glm::vec3 translate_{0.f};
};

}  // namespace oqbench
