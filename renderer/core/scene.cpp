#include "renderer/core/scene.hpp"

namespace oqbench {

bool is_degenerate(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n = glm::cross(b - a, c - a);
  return n.x == 0.f && n.y == 0.f && n.z == 0.f;
}

glm::vec3 Scene::geometric_normal(std::size_t tri) const {
  const glm::vec3 a = corner(tri, 0);
  return glm::cross(corner(tri, 1) - a, corner(tri, 2) - a);
}

Bounds Scene::bounds() const {
  Bounds b;
  for (const glm::vec3& p : positions) b.grow(p);
  return b;
}

SceneStats Scene::stats() const {
  SceneStats s;
  s.triangles = triangle_count();
  for (std::size_t i = 0; i < s.triangles; ++i)
    if (is_degenerate(corner(i, 0), corner(i, 1), corner(i, 2))) ++s.degenerate_triangles;
  s.vertices = source_vertices;
  s.materials = materials.size();
  s.has_vertex_normals = has_vertex_normals;
  s.bounds = bounds();
  return s;
}

}  // namespace oqbench
