#include "renderer/scene/torus_knot.hpp"

#include "renderer/scene/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace oqbench {
namespace {

// Length of the default knot's centre line over its tube's circumference: the along/around
// ratio that makes the quads roughly square.
constexpr double kAspect = 7.5;

struct Frame {
  glm::dvec3 point, normal, binormal;
};

// Point on the knot and an orthonormal frame across it. The normal is the offset from the
// torus' core circle made orthogonal to the tangent: that offset is never parallel to the
// tangent (whose component along the core is at least (R - r) p > 0), unlike a Frenet frame,
// which fails where the curvature vanishes.
Frame knot_frame(const TorusKnot& k, double t) {
  const double p = k.p, q = k.q, R = k.radius, r = k.winding_radius;
  const double cq = std::cos(q * t), sq = std::sin(q * t), cp = std::cos(p * t), sp = std::sin(p * t);
  const glm::dvec3 point((R + r * cq) * cp, (R + r * cq) * sp, r * sq);
  const glm::dvec3 tangent = glm::normalize(
      glm::dvec3(-r * q * sq * cp - (R + r * cq) * p * sp, -r * q * sq * sp + (R + r * cq) * p * cp, r * q * cq));
  const glm::dvec3 offset = point - glm::dvec3(R * cp, R * sp, 0.0);
  const glm::dvec3 normal = glm::normalize(offset - glm::dot(offset, tangent) * tangent);
  return {point, normal, glm::cross(tangent, normal)};
}

}  // namespace

glm::dvec3 torus_knot_point(const TorusKnot& knot, double t) { return knot_frame(knot, t).point; }

TubeSegments torus_knot_segments(std::size_t triangles) {
  const double n = double(triangles);
  TubeSegments s;
  s.around = std::max(3, int(std::lround(std::sqrt(n / (2.0 * kAspect)))));
  s.along = std::max(3, int(std::lround(n / (2.0 * s.around))));
  return s;
}

void add_torus_knot(Scene& scene, const TorusKnot& knot, TubeSegments segments, const glm::vec3& centre, float scale,
                    std::uint32_t material) {
  if (segments.along < 3 || segments.around < 3 || !(scale > 0.f))
    throw std::invalid_argument("add_torus_knot: needs >= 3 x 3 segments and scale > 0");
  const int nu = segments.along, nv = segments.around;
  // The lattice of corners and normals, computed once so that shared corners are identical.
  std::vector<glm::vec3> pos(std::size_t(nu) * std::size_t(nv)), nor(pos.size());
  for (int u = 0; u < nu; ++u) {
    const Frame f = knot_frame(knot, 2.0 * std::numbers::pi * u / nu);
    for (int v = 0; v < nv; ++v) {
      const double phi = 2.0 * std::numbers::pi * v / nv;
      const glm::dvec3 n = std::cos(phi) * f.normal + std::sin(phi) * f.binormal;
      pos[std::size_t(u) * nv + v] = centre + scale * glm::vec3(f.point + knot.tube_radius * n);
      nor[std::size_t(u) * nv + v] = glm::vec3(n);
    }
  }
  auto idx = [&](int u, int v) { return std::size_t(u % nu) * nv + std::size_t(v % nv); };
  auto tri = [&](std::size_t a, std::size_t b, std::size_t c) {
    // Wind so that e1 x e2 agrees with the (outward) corner normals.
    if (glm::dot(glm::cross(pos[b] - pos[a], pos[c] - pos[a]), nor[a] + nor[b] + nor[c]) < 0.f) std::swap(b, c);
    add_triangle(scene, pos[a], pos[b], pos[c], nor[a], nor[b], nor[c], material);
  };
  for (int u = 0; u < nu; ++u)
    for (int v = 0; v < nv; ++v) {
      tri(idx(u, v), idx(u + 1, v), idx(u + 1, v + 1));
      tri(idx(u, v), idx(u + 1, v + 1), idx(u, v + 1));
    }
}

}  // namespace oqbench
