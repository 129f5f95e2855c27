#pragma once
// A camera circling a centre: frame f of N is at angle a = start + (end - start) * f / (N - 1)
// (degrees, counter-clockwise seen from above, i.e. right-handed about `up`) on the circle of
// `radius` around `center` lifted by `height` along `up`, looking at `look_at`.
// Angle 0 lies along the reference axis: +X projected onto the orbit plane (+Z when up is
// within 25 degrees of X). The first and last frames are at start and end; for a closed loop
// without a repeated frame use end = start + 360 * (N - 1) / N.
#include "renderer/camera/camera_path.hpp"

#include <glm/glm.hpp>

namespace oqbench {

struct Orbit {
  glm::vec3 center{0.f};
  float radius = 1.f;
  float height = 0.f;
  float start_deg = 0.f;
  float end_deg = 360.f;
  glm::vec3 up{0.f, 1.f, 0.f};
  glm::vec3 look_at{0.f};
  float fov_y_deg = 60.f;
  float near = 0.01f;
  float far = 1000.f;
};

class OrbitPath final : public CameraPath {
 public:
  // Throws InputError for radius <= 0, a zero up vector, frames < 1 or an unusable pose.
  OrbitPath(const Orbit& orbit, int frames);

  int frames() const override { return frames_; }
  CameraPose at(int frame) const override;
  double angle_deg(int frame) const;

 private:
  Orbit orbit_;
  int frames_;
  glm::dvec3 up_, e1_, e2_;  // unit up, angle-0 axis, angle-90 axis
};

}  // namespace oqbench
