#include "renderer/camera/orbit_path.hpp"

#include "renderer/camera/pose_check.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace oqbench {

OrbitPath::OrbitPath(const Orbit& orbit, int frames) : orbit_(orbit), frames_(frames) {
  check_frame_count(frames);
  if (!(orbit.radius > 0.f) || !std::isfinite(orbit.radius))
    throw InputError(fmt::format("orbit: radius must be > 0 (got {})", orbit.radius));
  if (!(glm::length(orbit.up) > 0.f)) throw InputError("orbit: the up vector is zero");
  up_ = glm::normalize(glm::dvec3(orbit.up));
  const glm::dvec3 ref = std::abs(up_.x) > std::cos(glm::radians(25.0)) ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  e1_ = glm::normalize(ref - glm::dot(ref, up_) * up_);
  e2_ = glm::cross(up_, e1_);  // e1 rotated by +90 degrees about up
  for (int f = 0; f < frames_; ++f) check_pose(at(f), fmt::format("orbit frame {}", f));
}

double OrbitPath::angle_deg(int frame) const {
  check_frame(frame);
  if (frames_ == 1) return orbit_.start_deg;
  return double(orbit_.start_deg) + double(orbit_.end_deg - orbit_.start_deg) * double(frame) / double(frames_ - 1);
}

CameraPose OrbitPath::at(int frame) const {
  const double a = glm::radians(angle_deg(frame));
  const glm::dvec3 pos = glm::dvec3(orbit_.center) + double(orbit_.radius) * (std::cos(a) * e1_ + std::sin(a) * e2_) +
                         double(orbit_.height) * up_;
  CameraPose p;
  p.position = glm::vec3(pos);
  p.forward = glm::vec3(glm::dvec3(orbit_.look_at) - pos);
  p.up = glm::vec3(up_);
  p.fov_y_deg = orbit_.fov_y_deg;
  p.near = orbit_.near;
  p.far = orbit_.far;
  return p;
}

}  // namespace oqbench
