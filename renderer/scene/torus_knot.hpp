#pragma once
// A (p, q) torus knot swept by a circular tube: a smooth, closed, self-occluding tessellated
// object with per-vertex normals whose triangle count can be chosen.
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>

namespace oqbench {

struct TorusKnot {
  int p = 2;                    // turns around the symmetry axis (local z)
  int q = 3;                    // turns through the hole
  double radius = 1.0;          // of the torus the knot winds on
  double winding_radius = 0.5;  // of the torus' cross-section (the knot's distance from the core)
  double tube_radius = 0.3;     // of the swept tube (small enough that the tube never meets itself)
};

struct TubeSegments {
  int along = 3;   // segments along the knot
  int around = 3;  // segments around the tube
  std::size_t triangles() const { return 2 * std::size_t(along) * std::size_t(around); }
};

// The knot's centre line at parameter t in [0, 2 pi), in the local frame.
glm::dvec3 torus_knot_point(const TorusKnot& knot, double t);

// Segment counts whose 2 * along * around is close to `triangles` (within 1% for >= 2,000;
// never fewer than 3 x 3), with roughly square quads on the default knot.
TubeSegments torus_knot_segments(std::size_t triangles);

// Appends the knot, local frame scaled by `scale` and centred at `centre` (knot in the local
// xy plane, so it faces +z). The tube is watertight: the seams reuse the same lattice corners.
void add_torus_knot(Scene& scene, const TorusKnot& knot, TubeSegments segments, const glm::vec3& centre, float scale,
                    std::uint32_t material);

}  // namespace oqbench
