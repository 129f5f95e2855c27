#include "renderer/core/pinhole_camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace oqbench {

PinholeCamera::PinholeCamera(const CameraPose& pose, int width, int height)
    : pose_(pose), width_(width), height_(height) {
  wd_ = glm::normalize(glm::dvec3(pose.forward));
  glm::dvec3 right = glm::cross(wd_, glm::dvec3(pose.up));
  if (glm::length(right) < 1e-12) {  // up parallel to forward: pick any perpendicular
    right = glm::cross(wd_, std::abs(wd_.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0));
  }
  right = glm::normalize(right);
  const glm::dvec3 up = glm::cross(right, wd_);
  const double scale = 2.0 * std::tan(glm::radians(double(pose.fov_y_deg)) * 0.5) / double(height);
  dud_ = right * scale;
  dvd_ = up * scale;
  w_ = glm::vec3(wd_);
  du_ = glm::vec3(dud_);
  dv_ = glm::vec3(dvd_);
}

glm::dvec3 PinholeCamera::direction_d(int x, int y) const {
  const double sx = double(x) + 0.5 - 0.5 * double(width_);
  const double sy = 0.5 * double(height_) - double(y) - 0.5;
  return glm::normalize(wd_ + sx * dud_ + sy * dvd_);
}

glm::mat4 PinholeCamera::view() const { return glm::lookAt(pose_.position, pose_.position + w_, glm::normalize(dv_)); }

glm::mat4 PinholeCamera::projection() const {
  const float aspect = float(width_) / float(height_);
  return glm::perspective(glm::radians(pose_.fov_y_deg), aspect, pose_.near, pose_.far);
}

}  // namespace oqbench
