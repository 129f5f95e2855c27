#include "renderer/oq/frame/frame_materials.hpp"

#include <cstdint>

namespace oqbench::oq {

FrameMaterialOptics frame_material_optics(const Material& m) {
  const OpticalProperties o = optical_properties(m);
  FrameMaterialOptics f;
  f.mirror = o.reflective ? o.mirror : glm::vec3(0.f);
  f.fresnel_ior = o.fresnel ? o.ior : 0.f;
  f.direct = o.direct;
  f.takes_direct_light = takes_direct_light(m, o);
  return f;
}

bool scene_has_mirrors(const Scene& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  for (const std::uint32_t id : scene.material_ids)
    if (id < used.size()) used[id] = true;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i] && optical_properties(scene.materials[i]).reflective) return true;
  return false;
}

}  // namespace oqbench::oq
