#include "renderer/camera/keyframe_path.hpp"

#include "renderer/camera/pose_check.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace oqbench {

namespace {

const std::vector<Keyframe>& validated(const std::vector<Keyframe>& keys) {
  if (keys.size() < 2)
    throw InputError(
        fmt::format("a keyframed path needs at least 2 keyframes (got {}); use a static view for one", keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!std::isfinite(keys[i].time)) throw InputError(fmt::format("keyframe {}: time must be finite", i));
    if (i > 0 && !(keys[i].time > keys[i - 1].time))
      throw InputError(fmt::format("keyframe {}: time {} must be greater than keyframe {}'s time {}", i, keys[i].time,
                                   i - 1, keys[i - 1].time));
  }
  return keys;
}

template <class F>
std::vector<double> field(const std::vector<Keyframe>& keys, F get) {
  std::vector<double> out;
  out.reserve(keys.size());
  for (const Keyframe& k : keys) out.push_back(double(get(k)));
  return out;
}

std::vector<glm::dvec3> positions_of(const std::vector<Keyframe>& keys) {
  std::vector<glm::dvec3> pts;
  pts.reserve(keys.size());
  for (const Keyframe& k : keys) pts.push_back(k.view.position);
  return pts;
}

// At least 2 keys (validated).
std::vector<glm::dvec3> targets_of(const std::vector<Keyframe>& keys) {
  double path_length = 0.0;
  for (std::size_t i = 1; i < keys.size(); ++i)
    path_length += glm::length(keys[i].view.position - keys[i - 1].view.position);
  const double reach = path_length > 0.0 ? path_length / double(keys.size() - 1) : 1.0;
  std::vector<glm::dvec3> pts;
  pts.reserve(keys.size());
  for (const Keyframe& k : keys)
    pts.push_back(k.view.look_at ? *k.view.look_at : k.view.position + reach * glm::normalize(k.view.forward));
  return pts;
}

MonotoneCubic parameter_of(const std::vector<Keyframe>& keys, const CentripetalSpline& s) {
  std::vector<double> knots;
  knots.reserve(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) knots.push_back(s.knot(i));
  return MonotoneCubic(field(keys, [](const Keyframe& k) { return k.time; }), std::move(knots));
}

}  // namespace

KeyframePath::KeyframePath(std::vector<Keyframe> keys, int frames)
    : keys_(validated(keys)),
      targets_(targets_of(keys_)),
      frames_(frames),
      position_(positions_of(keys_)),
      look_at_(targets_),
      position_param_(parameter_of(keys_, position_)),
      look_at_param_(parameter_of(keys_, look_at_)),
      up_{MonotoneCubic(field(keys_, [](const Keyframe& k) { return k.time; }),
                        field(keys_, [](const Keyframe& k) { return k.view.up.x; })),
          MonotoneCubic(field(keys_, [](const Keyframe& k) { return k.time; }),
                        field(keys_, [](const Keyframe& k) { return k.view.up.y; })),
          MonotoneCubic(field(keys_, [](const Keyframe& k) { return k.time; }),
                        field(keys_, [](const Keyframe& k) { return k.view.up.z; }))},
      fov_(field(keys_, [](const Keyframe& k) { return k.time; }),
           field(keys_, [](const Keyframe& k) { return k.view.fov_y_deg; })),
      near_(field(keys_, [](const Keyframe& k) { return k.time; }),
            field(keys_, [](const Keyframe& k) { return k.view.near; })),
      far_(field(keys_, [](const Keyframe& k) { return k.time; }),
           field(keys_, [](const Keyframe& k) { return k.view.far; })) {
  check_frame_count(frames);
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    CameraPose p = at_time(keys_[i].time);
    check_pose(p, fmt::format("keyframe {}", i));
  }
  // Between keyframes the look-at curve may cross the position curve, or up may flip through zero.
  for (int f = 0; f < frames_; ++f) check_pose(at(f), fmt::format("frame {} (time {})", f, time_of(f)));
}

double KeyframePath::time_of(int frame) const {
  check_frame(frame);
  const double t0 = keys_.front().time, t1 = keys_.back().time;
  if (frames_ == 1 || frame == 0) return t0;
  if (frame == frames_ - 1) return t1;
  return t0 + (t1 - t0) * double(frame) / double(frames_ - 1);
}

CameraPose KeyframePath::at(int frame) const { return at_time(time_of(frame)); }

CameraPose KeyframePath::at_time(double t) const {
  // Snap to a keyframe closer than rounding noise, so that the path is exactly there.
  const double tol = 1e-9 * (keys_.back().time - keys_.front().time);
  glm::dvec3 pos, target;
  glm::vec3 up;
  float fov, znear, zfar;
  const auto key =
      std::find_if(keys_.begin(), keys_.end(), [&](const Keyframe& k) { return std::abs(k.time - t) <= tol; });
  if (key != keys_.end()) {
    const CameraView& v = key->view;
    pos = v.position;
    target = targets_[std::size_t(key - keys_.begin())];
    up = v.up;
    fov = v.fov_y_deg;
    znear = v.near;
    zfar = v.far;
  } else {
    pos = position_(position_param_(t));
    target = look_at_(look_at_param_(t));
    up = glm::vec3(float(up_[0](t)), float(up_[1](t)), float(up_[2](t)));
    fov = float(fov_(t));
    znear = float(near_(t));
    zfar = float(far_(t));
  }
  CameraPose p;
  p.position = glm::vec3(pos);
  p.forward = glm::vec3(target - pos);
  const float len = glm::length(up);
  p.up = len > 0.f ? up / len : up;
  p.fov_y_deg = fov;
  p.near = znear;
  p.far = zfar;
  return p;
}

}  // namespace oqbench
