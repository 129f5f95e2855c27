#pragma once
// Property checks on Scenes shared by the scene tests.
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace oqbench::test {

// The largest | |n| - 1 | over all stored normals.
inline float max_normal_error(const Scene& s) {
  float e = 0.f;
  for (const glm::vec3& n : s.normals) e = std::max(e, std::abs(glm::length(n) - 1.f));
  return e;
}

// Arrays have the sizes the Scene contract asks for.
inline bool well_formed(const Scene& s) {
  const std::size_t t = s.triangle_count();
  if (s.positions.size() != 3 * t || s.normals.size() != 3 * t) return false;
  if (!s.texcoords.empty() && s.texcoords.size() != 3 * t) return false;
  if (s.materials.empty()) return false;
  for (std::uint32_t m : s.material_ids)
    if (m >= s.materials.size()) return false;
  return true;
}

// How many triangle edges (over triangles [first, last)) are not shared by exactly two triangles
// of that range with opposite orientation: 0 for a closed, consistently wound surface.
inline std::size_t open_edges(const Scene& s, std::size_t first, std::size_t last) {
  using P = std::tuple<float, float, float>;
  auto key = [](const glm::vec3& p) { return P{p.x, p.y, p.z}; };
  std::map<std::pair<P, P>, int> directed;
  for (std::size_t t = first; t < last; ++t)
    for (int k = 0; k < 3; ++k) ++directed[{key(s.corner(t, k)), key(s.corner(t, (k + 1) % 3))}];
  std::size_t open = 0;
  for (const auto& [edge, count] : directed) {
    const auto it = directed.find({edge.second, edge.first});
    if (count != 1 || it == directed.end() || it->second != 1) ++open;
  }
  return open;
}

// Triangles of material `m`, as a [first, last) range; they must be contiguous.
inline std::pair<std::size_t, std::size_t> material_range(const Scene& s, std::uint32_t m) {
  const auto& ids = s.material_ids;
  const auto first = std::find(ids.begin(), ids.end(), m);
  const auto last = std::find_if(first, ids.end(), [m](std::uint32_t x) { return x != m; });
  return {std::size_t(first - ids.begin()), std::size_t(last - ids.begin())};
}

inline std::uint32_t material_id(const Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.materials.size(); ++i)
    if (s.materials[i].name == name) return std::uint32_t(i);
  return kNoHit;
}

// Closest hit by brute force (Moeller-Trumbore in double), for small scenes.
inline Hit brute_force_closest(const Scene& s, const glm::vec3& org, const glm::vec3& dir) {
  Hit best;
  double best_t = 1e300;
  const glm::dvec3 o(org), d(dir);
  for (std::size_t i = 0; i < s.triangle_count(); ++i) {
    const glm::dvec3 a(s.corner(i, 0)), b(s.corner(i, 1)), c(s.corner(i, 2));
    const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-300) continue;
    const glm::dvec3 tv = o - a;
    const double u = glm::dot(tv, p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 q = glm::cross(tv, e1);
    const double v = glm::dot(d, q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = glm::dot(e2, q) / det;
    if (t > 1e-9 && t < best_t) {
      best_t = t;
      best = Hit{float(t), std::uint32_t(i), float(u), float(v)};
    }
  }
  return best;
}

}  // namespace oqbench::test
