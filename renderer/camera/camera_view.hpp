#pragma once
// A camera view as configs and keyframes give it: where the camera is, what it looks at (a point,
// or a direction when no point is given), its up vector, vertical field of view and clip planes.
#include "renderer/core/pinhole_camera.hpp"

#include <glm/glm.hpp>

#include <optional>

namespace oqbench {

struct CameraView {
  glm::dvec3 position{0.0};
  std::optional<glm::dvec3> look_at;   // the point looked at; none: along `forward`
  glm::dvec3 forward{0.0, 0.0, -1.0};  // need not be unit
  glm::vec3 up{0.f, 1.f, 0.f};
  float fov_y_deg = 60.f;
  float near = 0.01f;
  float far = 1000.f;
};

// The view of a pose: its position, looking along its forward.
CameraView view_of(const CameraPose& pose);
// The pose of a view: forward = look_at - position (in double), or the view's forward.
CameraPose pose_of(const CameraView& view);

}  // namespace oqbench
