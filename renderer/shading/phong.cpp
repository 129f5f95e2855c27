#include "renderer/shading/phong.hpp"

#include "renderer/core/secondary_rays.hpp"

#include <algorithm>
#include <cmath>

namespace oqbench {

SurfacePoint surface_point(const Scene& scene, const Hit& h, const glm::vec3& eye) {
  SurfacePoint s;
  s.p = hit_position(scene, h);
  s.v = glm::normalize(eye - s.p);
  const glm::vec3 ng = scene.geometric_normal(h.prim);
  const float ngl = glm::length(ng);
  s.degenerate = !(ngl > 0.f);
  s.outward = s.degenerate ? glm::vec3(0.f) : ng / ngl;
  s.ng = s.degenerate ? -s.v : s.outward;
  if (glm::dot(s.ng, s.v) < 0.f) s.ng = -s.ng;
  const float w = 1.f - h.u - h.v;
  glm::vec3 n =
      w * scene.normals[3 * h.prim] + h.u * scene.normals[3 * h.prim + 1] + h.v * scene.normals[3 * h.prim + 2];
  const float nl = glm::length(n);
  n = nl > 0.f ? n / nl : s.ng;
  if (glm::dot(n, s.ng) < 0.f) n = -n;
  s.n = n;
  return s;
}

bool faces_light(const SurfacePoint& s, const glm::vec3& light) {
  return glm::dot(s.ng, glm::normalize(light - s.p)) > 0.f;
}

glm::vec3 phong(const Material& m, const SurfacePoint& s, const glm::vec3& light, float ambient, bool lit) {
  glm::vec3 c = ambient * m.kd;
  if (!lit) return c;
  const glm::vec3 l = glm::normalize(light - s.p);
  c += m.kd * std::max(0.f, glm::dot(s.n, l));
  if (m.ns > 0.f && (m.ks.x > 0.f || m.ks.y > 0.f || m.ks.z > 0.f)) {
    const glm::vec3 r = glm::reflect(-l, s.n);
    c += m.ks * std::pow(std::max(0.f, glm::dot(r, s.v)), m.ns);
  }
  return c;
}

}  // namespace oqbench
