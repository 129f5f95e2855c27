#pragma once
// The Whitted split at one hit: the reflected and the refracted direction and what fraction of the
// light each carries, for rays entering AND leaving an object.
//
// Inside or outside is decided by the geometric (winding) normal, the object's outward side:
// a ray travelling against it enters (n1 = 1, n2 = ior), one travelling along it leaves
// (n1 = ior, n2 = 1); the medium outside every object is air (index 1). Directions use the
// interpolated shading normal (smooth spheres refract smoothly) unless that would send the ray to
// the wrong side of the triangle (a reflection below it, a refraction staying in front of it):
// then the geometric normal is used.
//
// Weights: with Fresnel, reflection = mirror R and refraction = transmission (1 - R); without it,
// mirror and transmission. Under total internal reflection there is no refracted ray and the
// transmitted share is reflected as well (R = 1 with Fresnel; mirror + transmission without).
#include "renderer/shading/optical_properties.hpp"
#include "renderer/shading/phong.hpp"

#include <glm/glm.hpp>

namespace oqbench {

struct Scatter {
  bool entering = false;     // travelling against the outward normal
  float n1 = 1.f, n2 = 1.f;  // indices on the incident and on the far side
  bool total_internal_reflection = false;
  float fresnel = 0.f;            // R (0 when the material is not Fresnel-weighted)
  glm::vec3 incident_side{0.f};   // unit geometric normal on the side the ray came from
  glm::vec3 reflect_dir{0.f};     // unit
  glm::vec3 refract_dir{0.f};     // unit; meaningful when refract_weight > 0
  glm::vec3 reflect_weight{0.f};  // zero: no reflected ray
  glm::vec3 refract_weight{0.f};  // zero: no refracted ray
};

// `incident`: unit direction of the ray that hit `s` (not degenerate). `refract_exits` false is the
// thesis's front-face-only refraction: a ray leaving a refractive object goes on unbent, with its
// whole transmitted share and no internal reflection (ShadingParams::refract_exits).
Scatter scatter(const glm::vec3& incident, const SurfacePoint& s, const OpticalProperties& optics,
                bool refract_exits = true);

}  // namespace oqbench
