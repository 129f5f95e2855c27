#pragma once
// Direct Phong lighting from a point light, the same for every method and every bounce:
//   c = Ia Kd + [lit] (Kd max(0, N.L) + Ks max(0, R.V)^Ns),  R = reflect(-L, N)
// (the formulas of the direct shading, renderer/whitted/direct_shading.cpp, kept here so that the Whitted tracer shades secondary hits the
// same way as primary ones).
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

namespace oqbench {

// A hit seen from a viewer: the point and its normals, oriented towards the viewer.
struct SurfacePoint {
  glm::vec3 p{0.f};         // hit position from the triangle's corners and barycentrics
  glm::vec3 v{0.f};         // unit, from p towards the viewer (the ray's origin)
  glm::vec3 ng{0.f};        // unit geometric normal on the viewer's side (v for a degenerate triangle)
  glm::vec3 n{0.f};         // unit interpolated shading normal, turned to ng's side (ng if none)
  glm::vec3 outward{0.f};   // unit winding normal e1 x e2 (the triangle's front), zero if degenerate
  bool degenerate = false;  // zero-area triangle: no normal of its own
};

// `hit` must be a hit; `eye` is where the ray came from (camera position, or a secondary ray's origin).
SurfacePoint surface_point(const Scene& scene, const Hit& hit, const glm::vec3& eye);

// Whether the surface faces the light (unlit without a shadow test when it does not).
bool faces_light(const SurfacePoint& s, const glm::vec3& light);

// The Phong colour above, unclamped; `lit` says whether the light reaches the point.
glm::vec3 phong(const Material& m, const SurfacePoint& s, const glm::vec3& light, float ambient, bool lit);

}  // namespace oqbench
