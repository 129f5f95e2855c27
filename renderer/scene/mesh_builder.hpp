#pragma once
// Appending geometry to a Scene's triangle soup (procedural scenes): flat and smooth triangles,
// quads and boxes whose winding is chosen so that the geometric normal (e1 x e2) faces the way
// asked for, which keeps stored normals and winding consistent.
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace oqbench {

// The unit normal of triangle (a, b, c) from e1 x e2 computed in double precision (so tiny
// triangles keep their normal); `fallback` when the triangle has no area.
glm::vec3 face_normal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                      const glm::vec3& fallback = glm::vec3(0.f, 1.f, 0.f));

// Adds a material and returns its id.
std::uint32_t add_material(Scene& scene, const Material& material);

// Triangle with per-corner normals (normalised here).
void add_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& na,
                  const glm::vec3& nb, const glm::vec3& nc, std::uint32_t material);
// Triangle with its face normal at every corner.
void add_flat_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                       std::uint32_t material);
// Planar quad a-b-c-d (a convex outline, either winding) as triangles (a,b,c), (a,c,d), wound so
// that the normal points along `facing`.
void add_quad(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
              const glm::vec3& facing, std::uint32_t material);

enum class Facing { outward, inward };
// Axis-aligned box [lo, hi] as 12 triangles with normals facing out of (or into) the box.
// Without the bottom (y = lo.y) face it has 10: for boxes standing on a floor, whose bottom
// would be coplanar with the floor and make closest hits ambiguous.
void add_box(Scene& scene, const glm::vec3& lo, const glm::vec3& hi, std::uint32_t material,
             Facing facing = Facing::outward, bool with_bottom = true);

// UV sphere with smooth (radial) normals: `segments` (>= 3) around the y axis, `rings` (>= 2)
// from pole to pole; 2 * segments * (rings - 1) triangles, watertight (seam and poles shared).
void add_uv_sphere(Scene& scene, int segments, int rings, const glm::vec3& centre, float radius,
                   std::uint32_t material);

// Number of distinct corner positions (for Scene::source_vertices of procedural scenes).
std::size_t count_distinct_positions(const std::vector<glm::vec3>& positions);

}  // namespace oqbench
