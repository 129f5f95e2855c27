#include "renderer/shading/optical_properties.hpp"

#include <algorithm>

namespace oqbench {

namespace {

bool any_positive(const glm::vec3& v) { return v.x > 0.f || v.y > 0.f || v.z > 0.f; }

bool one_of(int illum, std::initializer_list<int> models) {
  return std::find(models.begin(), models.end(), illum) != models.end();
}

}  // namespace

void finish(OpticalProperties& o) {
  o.refractive = any_positive(o.transmission);
  // With Fresnel weighting an index-matched surface (ior 1) reflects nothing.
  o.reflective = any_positive(o.mirror) && !(o.fresnel && o.ior == 1.f);
}

bool takes_direct_light(const Material& m, const OpticalProperties& o) {
  return o.direct > 0.f && (any_positive(m.kd) || (any_positive(m.ks) && m.ns > 0.f));
}

OpticalProperties optical_properties(const Material& m) {
  OpticalProperties o;
  const glm::vec3 tf = glm::clamp(m.tf, glm::vec3(0.f), glm::vec3(1.f));
  const float d = std::clamp(m.d, 0.f, 1.f);
  if (one_of(m.illum, {4, 6, 7, 9})) {
    o.transmission = tf;
    o.ior = m.ni > 0.f ? m.ni : 1.f;
  } else if (d < 1.f) {
    o.transmission = (1.f - d) * tf;
    o.ior = 1.f;
    o.direct = d;
  }
  const bool transparent = any_positive(o.transmission);
  const bool glossy = any_positive(m.ks) && m.ns > 0.f;
  o.fresnel = transparent && (m.illum == 7 || glossy);
  if (one_of(m.illum, {3, 4, 5, 6, 7})) o.mirror = glm::clamp(m.ks, glm::vec3(0.f), glm::vec3(1.f));
  if (o.fresnel) o.mirror = glm::vec3(1.f);
  finish(o);
  return o;
}

OpticalProperties apply_override(OpticalProperties o, const MaterialOverride& v) {
  if (v.mirror) o.mirror = *v.mirror;
  if (v.transmission) o.transmission = *v.transmission;
  if (v.ior) o.ior = *v.ior;
  if (v.direct) o.direct = *v.direct;
  if (v.fresnel) o.fresnel = *v.fresnel;
  finish(o);
  return o;
}

std::vector<OpticalProperties> optical_properties(const Scene& scene) {
  std::vector<OpticalProperties> out;
  out.reserve(scene.materials.size());
  for (const Material& m : scene.materials) out.push_back(optical_properties(m));
  return out;
}

}  // namespace oqbench
