#include "renderer/camera/camera_view.hpp"

namespace oqbench {

CameraView view_of(const CameraPose& p) {
  CameraView v;
  v.position = glm::dvec3(p.position);
  v.forward = glm::dvec3(p.forward);
  v.up = p.up;
  v.fov_y_deg = p.fov_y_deg;
  v.near = p.near;
  v.far = p.far;
  return v;
}

CameraPose pose_of(const CameraView& v) {
  CameraPose p;
  p.position = glm::vec3(v.position);
  p.forward = glm::vec3(v.look_at ? *v.look_at - v.position : v.forward);
  p.up = v.up;
  p.fov_y_deg = v.fov_y_deg;
  p.near = v.near;
  p.far = v.far;
  return p;
}

}  // namespace oqbench
