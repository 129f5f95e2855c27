#include "renderer/shading/fresnel.hpp"

#include <algorithm>
#include <cmath>

namespace oqbench {

float fresnel_dielectric(float cos_i, float n1, float n2) {
  // Double precision: the critical angle is a sharp edge and the formulas cancel near it.
  const double ci = std::clamp(double(cos_i), 0.0, 1.0);
  const double si = std::sqrt(std::max(0.0, 1.0 - ci * ci));
  const double st = double(n1) / double(n2) * si;
  if (st >= 1.0) return 1.f;
  const double ct = std::sqrt(std::max(0.0, 1.0 - st * st));
  const double s_den = n1 * ci + n2 * ct;
  const double p_den = n2 * ci + n1 * ct;
  if (!(s_den > 0.0) || !(p_den > 0.0)) return 1.f;  // grazing at the critical angle
  const double rs = (n1 * ci - n2 * ct) / s_den;
  const double rp = (n2 * ci - n1 * ct) / p_den;
  return float(std::clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0));
}

glm::vec3 reflect(const glm::vec3& incident, const glm::vec3& normal) {
  return incident - 2.f * glm::dot(incident, normal) * normal;
}

std::optional<glm::vec3> refract(const glm::vec3& incident, const glm::vec3& normal, float n1, float n2) {
  if (n1 == n2) return incident;
  const glm::dvec3 i(incident);
  glm::dvec3 n(normal);
  double cos_i = -glm::dot(i, n);
  if (cos_i < 0.0) {  // the normal faced away from the incident side
    n = -n;
    cos_i = -cos_i;
  }
  cos_i = std::min(cos_i, 1.0);
  const double eta = double(n1) / double(n2);
  const double sin2_t = eta * eta * std::max(0.0, 1.0 - cos_i * cos_i);
  if (sin2_t > 1.0) return std::nullopt;
  const double cos_t = std::sqrt(1.0 - sin2_t);
  const glm::dvec3 t = eta * i + (eta * cos_i - cos_t) * n;
  return glm::vec3(glm::normalize(t));
}

std::optional<double> critical_angle(double n1, double n2) {
  if (!(n1 > n2)) return std::nullopt;
  return std::asin(n2 / n1);
}

}  // namespace oqbench
