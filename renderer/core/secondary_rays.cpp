#include "renderer/core/secondary_rays.hpp"

#include <cmath>

namespace oqbench {

glm::vec3 hit_position(const Scene& scene, const Hit& hit) {
  const glm::vec3 a = scene.corner(hit.prim, 0);
  const glm::vec3 b = scene.corner(hit.prim, 1);
  const glm::vec3 c = scene.corner(hit.prim, 2);
  return (1.f - hit.u - hit.v) * a + hit.u * b + hit.v * c;
}

float offset_epsilon(const glm::vec3& p, float scene_diagonal, float scale) {
  const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const float ulp = std::nextafter(m, kInfinity) - m;
  return scale * (1e-5f * scene_diagonal + 64.f * ulp);  // scale 1: exactly the rule's value
}

glm::vec3 offset_origin(const glm::vec3& p, const glm::vec3& unit_normal, float scene_diagonal, float scale) {
  return p + offset_epsilon(p, scene_diagonal, scale) * unit_normal;
}

std::optional<ViewedSurface> viewed_surface(const Scene& scene, const Hit& hit, const glm::vec3& eye) {
  if (!hit.hit()) return std::nullopt;
  const glm::vec3 ng = scene.geometric_normal(hit.prim);
  const float len = glm::length(ng);
  if (!(len > 0.f)) return std::nullopt;
  const glm::vec3 p = hit_position(scene, hit);
  const glm::vec3 n = ng / len;
  return ViewedSurface{p, glm::dot(n, eye - p) < 0.f ? -n : n};  // the viewer's side of the surface
}

Ray shadow_ray(const Scene& scene, const Hit& h, const glm::vec3& eye, const glm::vec3& light, float scene_diagonal,
               float offset_scale) {
  const std::optional<ViewedSurface> s = viewed_surface(scene, h, eye);
  if (!s) return Ray::inactive();
  const glm::vec3 p = s->p, n = s->n;
  if (!(glm::dot(n, light - p) > 0.f)) return Ray::inactive();  // faces away from the light: unlit
  const glm::vec3 o = offset_origin(p, n, scene_diagonal, offset_scale);
  Ray r;
  r.org = o;
  r.dir = light - o;
  r.tnear = 0.f;
  r.tfar = 1.f - 1e-4f;
  return r;
}

RayImage make_shadow_rays(const Scene& scene, std::span<const Hit> primary, int width, int height, const glm::vec3& eye,
                          const glm::vec3& light, float offset_scale) {
  RayImage out(width, height);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < out.rays.size(); ++i)
    out.rays[i] = shadow_ray(scene, primary[i], eye, light, diag, offset_scale);
  return out;
}

}  // namespace oqbench
