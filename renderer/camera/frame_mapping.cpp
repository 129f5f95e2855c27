#include "renderer/camera/frame_mapping.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace oqbench {

FrameMapping::FrameMapping(const std::array<std::string, 3>& axes, float scale, const glm::vec3& translate)
    : scale_(scale), translate_(translate) {
  if (!(scale > 0.f) || !std::isfinite(scale))
    throw InputError(fmt::format("frame mapping: scale must be > 0 (got {})", scale));
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    std::string_view a = axes[std::size_t(i)];
    float sign = 1.f;
    if (!a.empty() && (a.front() == '-' || a.front() == '+')) {
      sign = a.front() == '-' ? -1.f : 1.f;
      a.remove_prefix(1);
    }
    if (a.size() != 1 || a[0] < 'x' || a[0] > 'z')
      throw InputError(fmt::format("frame mapping: axis {} is '{}', expected x, y or z with an optional sign", i,
                                   axes[std::size_t(i)]));
    const int src = a[0] - 'x';
    if (seen[src])
      throw InputError(fmt::format("frame mapping: source axis {} is used twice (each of x, y, z once)", a[0]));
    seen[src] = true;
    source_axis_[std::size_t(i)] = src;
    sign_[std::size_t(i)] = sign;
  }
}

FrameMapping FrameMapping::z_up_to_y_up(float scale, const glm::vec3& translate) {
  return FrameMapping({"x", "z", "-y"}, scale, translate);
}

glm::vec3 FrameMapping::direction(const glm::vec3& d) const {
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = sign_[std::size_t(i)] * d[source_axis_[std::size_t(i)]];
  return out;
}

glm::vec3 FrameMapping::point(const glm::vec3& p) const { return scale_ * direction(p) + translate_; }

CameraPose FrameMapping::pose(const AilaLaineView& v) const {
  CameraPose p;
  p.position = point(v.position);
  p.forward = direction(v.forward);
  p.up = direction(v.up);
  p.fov_y_deg = v.fov;
  p.near = length(v.near);
  p.far = length(v.far);
  return p;
}

int FrameMapping::handedness() const {
  // Sign of the permutation times the product of the signs.
  const auto& s = source_axis_;
  const int inversions = (s[0] > s[1]) + (s[0] > s[2]) + (s[1] > s[2]);
  const float sign = sign_[0] * sign_[1] * sign_[2] * (inversions % 2 ? -1.f : 1.f);
  return sign > 0.f ? 1 : -1;
}

std::string FrameMapping::describe() const {
  std::string axes;
  for (int i = 0; i < 3; ++i)
    axes += fmt::format("{}{}{}", i ? ", " : "", sign_[std::size_t(i)] < 0.f ? "-" : "",
                        char('x' + source_axis_[std::size_t(i)]));
  return fmt::format("ours = {} * ({}) + ({}, {}, {})", scale_, axes, translate_.x, translate_.y, translate_.z);
}

}  // namespace oqbench
