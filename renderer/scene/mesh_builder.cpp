#include "renderer/scene/mesh_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace oqbench {

glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& fallback) {
  const glm::dvec3 n = glm::cross(glm::dvec3(b) - glm::dvec3(a), glm::dvec3(c) - glm::dvec3(a));
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return fallback;
  return glm::vec3(n / len);
}

std::uint32_t add_material(Scene& scene, const Material& material) {
  scene.materials.push_back(material);
  return static_cast<std::uint32_t>(scene.materials.size() - 1);
}

void add_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& na,
                  const glm::vec3& nb, const glm::vec3& nc, std::uint32_t material) {
  scene.positions.insert(scene.positions.end(), {a, b, c});
  scene.normals.insert(scene.normals.end(), {glm::normalize(na), glm::normalize(nb), glm::normalize(nc)});
  scene.material_ids.push_back(material);
}

void add_flat_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                       std::uint32_t material) {
  const glm::vec3 n = face_normal(a, b, c);
  add_triangle(scene, a, b, c, n, n, n, material);
}

void add_quad(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
              const glm::vec3& facing, std::uint32_t material) {
  if (glm::dot(glm::cross(b - a, c - a), facing) >= 0.f) {
    add_flat_triangle(scene, a, b, c, material);
    add_flat_triangle(scene, a, c, d, material);
  } else {
    add_flat_triangle(scene, a, c, b, material);
    add_flat_triangle(scene, a, d, c, material);
  }
}

void add_box(Scene& scene, const glm::vec3& lo, const glm::vec3& hi, std::uint32_t material, Facing facing,
             bool with_bottom) {
  const float s = facing == Facing::outward ? 1.f : -1.f;
  // Corner k has x from bit 0, y from bit 1, z from bit 2.
  auto p = [&](int k) { return glm::vec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z); };
  struct Face {
    std::array<int, 4> corners;  // around the face
    glm::vec3 normal;            // outward
  };
  const std::array<Face, 6> faces{{
      {{0, 2, 6, 4}, {-1, 0, 0}},
      {{1, 3, 7, 5}, {1, 0, 0}},
      {{0, 1, 5, 4}, {0, -1, 0}},
      {{2, 3, 7, 6}, {0, 1, 0}},
      {{0, 1, 3, 2}, {0, 0, -1}},
      {{4, 5, 7, 6}, {0, 0, 1}},
  }};
  for (const Face& f : faces) {
    if (!with_bottom && f.normal.y < 0.f) continue;
    add_quad(scene, p(f.corners[0]), p(f.corners[1]), p(f.corners[2]), p(f.corners[3]), s * f.normal, material);
  }
}

void add_uv_sphere(Scene& scene, int segments, int rings, const glm::vec3& centre, float radius,
                   std::uint32_t material) {
  if (segments < 3 || rings < 2 || !(radius > 0.f))
    throw std::invalid_argument("add_uv_sphere: needs segments >= 3, rings >= 2, radius > 0");
  // Unit directions on a (rings + 1) x segments lattice; the seam reuses column 0 and the poles
  // are exact, so neighbouring triangles share bit-identical corners.
  auto dir = [&](int ring, int seg) {
    if (ring == 0) return glm::dvec3(0.0, 1.0, 0.0);
    if (ring == rings) return glm::dvec3(0.0, -1.0, 0.0);
    const double theta = std::numbers::pi * ring / rings;
    const double phi = 2.0 * std::numbers::pi * (seg % segments) / segments;
    return glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
  };
  auto tri = [&](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    // Wind outwards: the radial direction at the centroid is the outside.
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0) std::swap(b, c);
    add_triangle(scene, centre + radius * glm::vec3(a), centre + radius * glm::vec3(b), centre + radius * glm::vec3(c),
                 glm::vec3(a), glm::vec3(b), glm::vec3(c), material);
  };
  for (int seg = 0; seg < segments; ++seg) {
    tri(dir(0, 0), dir(1, seg), dir(1, seg + 1));
    for (int ring = 1; ring + 1 < rings; ++ring) {
      tri(dir(ring, seg), dir(ring + 1, seg), dir(ring + 1, seg + 1));
      tri(dir(ring, seg), dir(ring + 1, seg + 1), dir(ring, seg + 1));
    }
    tri(dir(rings, 0), dir(rings - 1, seg + 1), dir(rings - 1, seg));
  }
}

std::size_t count_distinct_positions(const std::vector<glm::vec3>& positions) {
  std::vector<glm::vec3> p = positions;
  auto less = [](const glm::vec3& a, const glm::vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  std::sort(p.begin(), p.end(), less);
  return static_cast<std::size_t>(std::unique(p.begin(), p.end()) - p.begin());
}

}  // namespace oqbench
