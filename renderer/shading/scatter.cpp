#include "renderer/shading/scatter.hpp"

#include "renderer/shading/fresnel.hpp"

namespace oqbench {

Scatter scatter(const glm::vec3& incident, const SurfacePoint& s, const OpticalProperties& o, bool refract_exits) {
  Scatter out;
  const glm::vec3& I = incident;
  out.entering = glm::dot(I, s.outward) < 0.f;
  out.incident_side = out.entering ? s.outward : -s.outward;
  out.n1 = out.entering ? 1.f : o.ior;
  out.n2 = out.entering ? o.ior : 1.f;
  if (!out.entering && !refract_exits && o.refractive) {  // front face only: the back face is not there
    out.reflect_dir = I;
    out.refract_dir = I;
    out.refract_weight = o.transmission;
    return out;
  }
  const glm::vec3 ng = out.incident_side;
  const glm::vec3 ns = glm::dot(s.n, ng) < 0.f ? -s.n : s.n;  // shading normal on the incident side

  out.reflect_dir = reflect(I, ns);
  if (!(glm::dot(out.reflect_dir, ng) > 0.f)) out.reflect_dir = reflect(I, ng);
  out.reflect_dir = glm::normalize(out.reflect_dir);

  glm::vec3 normal = ns;
  std::optional<glm::vec3> t;
  if (o.refractive || o.fresnel) {
    t = refract(I, ns, out.n1, out.n2);
    if (t && !(glm::dot(*t, ng) < 0.f)) {  // stays in front of the triangle: use its own normal
      normal = ng;
      t = refract(I, ng, out.n1, out.n2);
      if (t && !(glm::dot(*t, ng) < 0.f)) t.reset();  // parallel to the triangle: nothing crosses
    }
  }
  out.total_internal_reflection = (o.refractive || o.fresnel) && !t;
  if (o.fresnel) {
    out.fresnel = t ? fresnel_dielectric(-glm::dot(I, normal), out.n1, out.n2) : 1.f;
    out.reflect_weight = o.mirror * out.fresnel;
    if (t && o.refractive) out.refract_weight = o.transmission * (1.f - out.fresnel);
  } else {
    out.reflect_weight = o.mirror;
    if (o.refractive) {
      if (t)
        out.refract_weight = o.transmission;
      else
        out.reflect_weight = glm::min(o.mirror + o.transmission, glm::vec3(1.f));
    }
  }
  if (t) out.refract_dir = *t;
  return out;
}

}  // namespace oqbench
