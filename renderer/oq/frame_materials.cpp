#include "renderer/oq/frame_materials.hpp"

#include <algorithm>
#include <cstdint>
#include <initializer_list>

namespace oq {

namespace {
bool any_positive(const glm::vec3& v) { return v.x > 0.f || v.y > 0.f || v.z > 0.f; }
bool one_of(int illum, std::initializer_list<int> models) {
  return std::find(models.begin(), models.end(), illum) != models.end();
}
}  // namespace

FrameMaterialOptics frame_material_optics(const Material& m) {
  const glm::vec3 tf = glm::clamp(m.tf, glm::vec3(0.f), glm::vec3(1.f));
  const float d = std::clamp(m.d, 0.f, 1.f);
  glm::vec3 transmission(0.f);
  float ior = 1.f, direct = 1.f;
  if (one_of(m.illum, {4, 6, 7, 9})) {
    transmission = tf;
    ior = m.ni > 0.f ? m.ni : 1.f;
  } else if (d < 1.f) {
    transmission = (1.f - d) * tf;
    direct = d;
  }
  const bool glossy = any_positive(m.ks) && m.ns > 0.f;
  const bool fresnel = any_positive(transmission) && (m.illum == 7 || glossy);
  glm::vec3 mirror(0.f);
  if (one_of(m.illum, {3, 4, 5, 6, 7})) mirror = glm::clamp(m.ks, glm::vec3(0.f), glm::vec3(1.f));
  if (fresnel) mirror = glm::vec3(1.f);
  const bool reflective = any_positive(mirror) && !(fresnel && ior == 1.f);
  FrameMaterialOptics o;
  o.mirror = reflective ? mirror : glm::vec3(0.f);
  o.fresnel_ior = fresnel ? ior : 0.f;
  o.direct = direct;
  o.takes_direct_light = direct > 0.f && (any_positive(m.kd) || glossy);
  return o;
}

bool scene_has_mirrors(const Scene& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  for (const std::uint32_t id : scene.material_ids)
    if (id < used.size()) used[id] = true;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i] && any_positive(frame_material_optics(scene.materials[i]).mirror)) return true;
  return false;
}

}  // namespace oq
