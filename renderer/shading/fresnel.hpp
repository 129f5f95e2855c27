#pragma once
// Reflection and refraction at a smooth dielectric interface: the mirror direction, Snell's law
// with total internal reflection, and the Fresnel reflectance of /work/shared/docs/oq-method.md
//   R = (Rs + Rp) / 2,  Rs = ((n1 cos i - n2 cos t) / (n1 cos i + n2 cos t))^2,
//                       Rp = ((n2 cos i - n1 cos t) / (n2 cos i + n1 cos t))^2,
//   R = 1 under total internal reflection, T = 1 - R.
// n1 is the index of refraction on the side the light comes from, n2 the other side.
#include <glm/glm.hpp>

#include <optional>

namespace oqbench {

// Reflectance for the cosine of the incidence angle `cos_i` (clamped to [0, 1]). Exactly 1 when
// sin t = (n1 / n2) sin i >= 1 (at and beyond the critical angle asin(n2 / n1)).
float fresnel_dielectric(float cos_i, float n1, float n2);

// R = I - 2 (I.N) N for an incident direction I and a unit normal N (either side).
glm::vec3 reflect(const glm::vec3& incident, const glm::vec3& normal);

// Snell's law for a unit incident direction I and a unit normal N; N may face either way (it is
// turned towards the incident side). The unit transmitted direction, or nullopt under total
// internal reflection (sin t > 1, i.e. strictly beyond the critical angle). n1 == n2 returns I.
std::optional<glm::vec3> refract(const glm::vec3& incident, const glm::vec3& normal, float n1, float n2);

// The critical angle asin(n2 / n1) in radians; nullopt when n1 <= n2 (no total internal reflection).
std::optional<double> critical_angle(double n1, double n2);

}  // namespace oqbench
