#pragma once
// The pinhole camera every method generates its primary rays with. Pixel (x, y), y = 0 the top
// row, has the ray  org = position,  dir = normalize(forward + (x + 0.5 - W/2) du + (H/2 - y - 0.5) dv)
// with du = right * 2 tan(fov_y/2) / H and dv = up' * 2 tan(fov_y/2) / H (square pixels).
// Shaders compute the same expression from the same vectors (see uniforms()).
#include <glm/glm.hpp>

namespace oqbench {

struct CameraPose {
  glm::vec3 position{0.f, 0.f, 0.f};
  glm::vec3 forward{0.f, 0.f, -1.f};  // need not be unit
  glm::vec3 up{0.f, 1.f, 0.f};
  float fov_y_deg = 60.f;  // vertical field of view
  float near = 0.01f;      // clip planes for rasterization passes
  float far = 1000.f;
};

class PinholeCamera {
 public:
  PinholeCamera(const CameraPose& pose, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  const CameraPose& pose() const { return pose_; }
  glm::vec3 origin() const { return pose_.position; }
  // Unit direction through the centre of pixel (x, y). Inline: it sits in the tracers' packet loops.
  glm::vec3 direction(int x, int y) const {
    const float sx = float(x) + 0.5f - 0.5f * float(width_);
    const float sy = 0.5f * float(height_) - float(y) - 0.5f;
    return glm::normalize(w_ + sx * du_ + sy * dv_);
  }
  // The same in double precision (the ground truth).
  glm::dvec3 direction_d(int x, int y) const;

  glm::vec3 forward() const { return w_; }  // unit
  glm::vec3 du() const { return du_; }      // per pixel to the right
  glm::vec3 dv() const { return dv_; }      // per pixel upwards
  // The same vectors in double, from which direction_d builds truth's camera rays.
  glm::dvec3 forward_d() const { return wd_; }
  glm::dvec3 du_d() const { return dud_; }
  glm::dvec3 dv_d() const { return dvd_; }
  // OpenGL view and projection matrices matching the ray generation (for rasterization passes).
  glm::mat4 view() const;
  glm::mat4 projection() const;

 private:
  CameraPose pose_;
  int width_, height_;
  glm::vec3 w_, du_, dv_;
  glm::dvec3 wd_, dud_, dvd_;
};

}  // namespace oqbench
