#include "renderer/camera/pose_check.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace oqbench {

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The sine of the angle between up and the view direction below which the image's orientation is
// undefined: PinholeCamera would have to pick a right vector of its own.
constexpr double kMinUpSine = 1e-6;
}  // namespace

bool up_parallel_to_view(const CameraPose& pose) {
  const glm::dvec3 f = glm::normalize(glm::dvec3(pose.forward));
  const glm::dvec3 u = glm::normalize(glm::dvec3(pose.up));
  return glm::length(glm::cross(f, u)) < kMinUpSine;
}

void check_pose(const CameraPose& pose, std::string_view what) {
  if (!finite(pose.position) || !finite(pose.forward) || !finite(pose.up))
    throw InputError(fmt::format("{}: position, forward and up must be finite", what));
  if (glm::length(pose.forward) <= 0.f)
    throw InputError(fmt::format("{}: the view direction is zero (look_at equals position?)", what));
  if (glm::length(pose.up) <= 0.f) throw InputError(fmt::format("{}: the up vector is zero", what));
  if (up_parallel_to_view(pose)) throw InputError(fmt::format("{}: up {}", what, kUpParallelToView));
  if (!(pose.fov_y_deg > 0.f && pose.fov_y_deg < 180.f))
    throw InputError(fmt::format("{}: fov {} must be in (0, 180) degrees", what, pose.fov_y_deg));
  if (!(pose.near > 0.f && pose.far > pose.near && std::isfinite(pose.far)))
    throw InputError(fmt::format("{}: needs 0 < near < far (got near {}, far {})", what, pose.near, pose.far));
}

void check_frame_count(int frames) {
  if (frames < 1) throw InputError(fmt::format("a camera path needs at least 1 frame (got {})", frames));
}

}  // namespace oqbench
