#pragma once
// What ray tracing needs of a material beyond Phong: how much it reflects (mirror), how much it
// transmits (transparency, refracted by Snell's law with index `ior`), and whether the two are
// weighted by the Fresnel equations. Derived from the MTL constants by a fixed mapping (below),
// optionally overridden per material by the config ([shading.materials.<name>]).
//
// MTL mapping (illum models as in the Wavefront MTL specification):
//   refractive  illum 4, 6, 7, 9 ("transparency: glass / refraction on"): transmission = Tf,
//               ior = Ni.  Any other illum with d < 1 (Tr > 0) "dissolves": transmission =
//               (1 - d) Tf, ior = 1 (a dissolve does not bend light), and the surface's own Phong
//               term is weighted by d.
//   reflective  illum 3..7 ("ray trace on") with Ks > 0: mirror = Ks.  Illum 8 and 9 reflect by a
//               map, not by ray tracing, and get no reflection rays.
//   Fresnel     illum 7 (refraction + Fresnel) and every glossy transparent surface (refractive
//               with Ks > 0 and Ns > 0): reflection weight = mirror * R, transmission weight =
//               transmission * (1 - R), R = fresnel_dielectric(...), and mirror = 1 (the MTL's Ks
//               is then the Phong highlight; R alone says how much is mirrored). Opaque illum 5
//               ("Fresnel on" for a mirror) keeps mirror = Ks: a metal's reflectance hardly
//               varies with angle, and the dielectric formula with the usual Ni = 1 would give 0.
// Every other material is opaque and diffuse/glossy only (Phong).
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace oqbench {

struct OpticalProperties {
  glm::vec3 mirror{0.f};        // reflection weight (times R when `fresnel`)
  glm::vec3 transmission{0.f};  // refraction weight (times 1 - R when `fresnel`)
  float ior = 1.f;              // index of refraction of the material (outside: 1, air)
  float direct = 1.f;           // weight of the surface's own (Phong) term
  bool fresnel = false;         // weight reflection/refraction by the Fresnel equations
  // Derived by finish(): whether rays of the kind can leave this material at all.
  bool reflective = false;  // mirror > 0, and (for Fresnel weighting) ior != 1
  bool refractive = false;  // transmission > 0
};

// A config override of one material: every field that is set replaces the mapped value.
struct MaterialOverride {
  std::optional<glm::vec3> mirror, transmission;
  std::optional<float> ior, direct;
  std::optional<bool> fresnel;
};

// Sets `reflective` / `refractive` from the values (call after changing them).
void finish(OpticalProperties& optics);

// The MTL mapping above.
OpticalProperties optical_properties(const Material& material);

// Whether a surface of this material takes direct light from the point light (so its hits need
// shadow rays): its own Phong term has weight, and it has a diffuse or a specular part.
bool takes_direct_light(const Material& material, const OpticalProperties& optics);
OpticalProperties apply_override(OpticalProperties optics, const MaterialOverride& override_);

// One entry per scene material (same index as Scene::materials), by the MTL mapping.
std::vector<OpticalProperties> optical_properties(const Scene& scene);

}  // namespace oqbench
