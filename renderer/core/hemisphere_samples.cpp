#include "renderer/core/hemisphere_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace oqbench {

double radical_inverse(std::uint64_t i, std::uint32_t base) {
  const double inv = 1.0 / double(base);
  double x = 0.0, scale = inv;
  for (; i > 0; i /= base, scale *= inv) x += double(i % base) * scale;
  return x;
}

glm::dvec2 halton23(int sample) {
  const auto i = std::uint64_t(sample) + 1;
  return {radical_inverse(i, 2), radical_inverse(i, 3)};
}

std::uint64_t pixel_hash(std::uint64_t seed, std::uint64_t pixel) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + pixel + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double pixel_rotation(std::uint64_t seed, std::uint64_t pixel) {
  return 2.0 * std::numbers::pi * double(pixel_hash(seed, pixel) >> 32) * 0x1p-32;
}

glm::dvec3 cosine_hemisphere(glm::dvec2 u) {
  const double r = std::sqrt(u.x), phi = 2.0 * std::numbers::pi * u.y;
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  return {x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y))};
}

TangentFrame tangent_frame(const glm::dvec3& n, double angle) {
  const glm::dvec3 a = glm::abs(n);
  glm::dvec3 perp(n.y, -n.x, 0.0);  // y or x largest
  if (a.z >= a.x && a.z >= a.y)
    perp = glm::dvec3(0.0, n.z, -n.y);
  else if (a.x >= a.y)
    perp = glm::dvec3(-n.z, 0.0, n.x);
  perp = glm::normalize(perp);
  const glm::dvec3 bi = glm::cross(n, perp);
  const double c = std::cos(angle), s = std::sin(angle);
  return {perp * c + bi * s, bi * c - perp * s, n};
}

glm::vec3 sampled_direction(const glm::vec3& n, int sample, std::uint64_t pixel, const SampleSpec& spec) {
  const glm::dvec3 nd = glm::normalize(glm::dvec3(n));
  const TangentFrame f = tangent_frame(nd, spec.rotate ? pixel_rotation(spec.seed, pixel) : 0.0);
  const glm::dvec3 l = cosine_hemisphere(halton23(sample));
  return glm::vec3(glm::normalize(l.x * f.t0 + l.y * f.t1 + l.z * f.n));
}

}  // namespace oqbench
