#pragma once
// A camera flying smoothly through keyframes. Position and look-at point each follow a centripetal
// Catmull-Rom curve; the curve parameter is a monotone C1 function of time (PCHIP through the
// keyframes' (time, knot) pairs), so the motion is C1 in time, never runs backwards, and is exactly
// at keyframe i at its time. up (normalised afterwards), fov, near and far follow PCHIP curves in
// time (no overshoot: a fov stays between its neighbouring keyframes' values).
// Frame f of N is at time t_first + (t_last - t_first) * f / (N - 1): the first and last frames are
// the first and last keyframes.
#include "renderer/camera/camera_path.hpp"
#include "renderer/camera/camera_view.hpp"
#include "renderer/camera/centripetal_spline.hpp"
#include "renderer/camera/monotone_cubic.hpp"

#include <glm/glm.hpp>

#include <array>
#include <vector>

namespace oqbench {

// A keyframe given by a direction (no look_at) looks at a point one mean keyframe step ahead
// (the path's length through the keyframes' positions over the steps between them; 1 when they
// all coincide), so that look-at points and positions are interpolated at comparable scales.
struct Keyframe {
  double time = 0.0;  // any unit; strictly increasing along the path
  CameraView view;
};

class KeyframePath final : public CameraPath {
 public:
  // At least 2 keyframes with strictly increasing times, frames >= 1, and a usable pose at every
  // frame; throws InputError otherwise.
  KeyframePath(std::vector<Keyframe> keys, int frames);

  int frames() const override { return frames_; }
  CameraPose at(int frame) const override;
  // The pose at any time (clamped to the keyframes' time range).
  CameraPose at_time(double t) const;
  double time_of(int frame) const;
  const std::vector<Keyframe>& keyframes() const { return keys_; }
  // The point each keyframe looks at (its look_at, or one step along its forward).
  const std::vector<glm::dvec3>& look_at_points() const { return targets_; }

 private:
  std::vector<Keyframe> keys_;
  std::vector<glm::dvec3> targets_;
  int frames_;
  CentripetalSpline position_, look_at_;
  MonotoneCubic position_param_, look_at_param_;  // time -> curve parameter
  std::array<MonotoneCubic, 3> up_;
  MonotoneCubic fov_, near_, far_;
};

}  // namespace oqbench
