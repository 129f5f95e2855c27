#pragma once
// What the frame path's reflection passes need of a material, derived from the MTL mapping of
// renderer/shading/optical_properties.hpp: the mirror weight (zero when
// the material casts no reflection rays), the index of refraction when the reflection is
// Fresnel-weighted (0 when not), the weight of the surface's own Phong term, and whether the
// surface takes direct light (a shadow ray at its hits). Config overrides ([shading.materials])
// are not applied to the frame path.
#include "renderer/core/scene.hpp"
#include "renderer/shading/optical_properties.hpp"

#include <glm/glm.hpp>

#include <vector>

namespace oqbench::oq {

struct FrameMaterialOptics {
  glm::vec3 mirror{0.f};
  float fresnel_ior = 0.f;
  float direct = 1.f;
  bool takes_direct_light = true;
};

FrameMaterialOptics frame_material_optics(const Material& material);

// Whether a material that some triangle of the scene uses casts reflection rays.
bool scene_has_mirrors(const Scene& scene);

}  // namespace oqbench::oq
