#pragma once
// The scene model shared by every method: a triangle soup with per-corner normals, materials and
// statistics. Triangle i has corners 3i, 3i+1, 3i+2 in `positions`/`normals`/`texcoords`, and
// material `material_ids[i]`. Triangle indices are the ids every method reports in its hits.
#include "renderer/core/bounds.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace oqbench {

// What the shading needs of an MTL material (names as in the MTL format).
struct Material {
  std::string name = "default";
  glm::vec3 ka{0.f};            // ambient
  glm::vec3 kd{0.7f};           // diffuse
  glm::vec3 ks{0.f};            // specular
  glm::vec3 ke{0.f};            // emission
  glm::vec3 tf{1.f};            // transmission filter
  float ns = 0.f;               // specular exponent
  float ni = 1.f;               // index of refraction
  float d = 1.f;                // opacity (1 - Tr)
  int illum = 2;                // illumination model
  std::string diffuse_texture;  // absolute path of map_Kd, empty if none
};

struct SceneStats {
  std::size_t triangles = 0;
  std::size_t degenerate_triangles = 0;  // zero area (repeated or collinear corners)
  std::size_t vertices = 0;              // distinct positions in the source, if known
  std::size_t materials = 0;
  bool has_vertex_normals = false;  // normals came from the file (else face normals)
  Bounds bounds;
};

struct Scene {
  std::string name;                         // short name used in the CSV (e.g. "sibenik")
  std::string source;                       // file path, or "builtin:<name>" for procedural scenes
  std::vector<glm::vec3> positions;         // 3 per triangle
  std::vector<glm::vec3> normals;           // 3 per triangle, unit length
  std::vector<glm::vec2> texcoords;         // 3 per triangle, or empty
  std::vector<std::uint32_t> material_ids;  // 1 per triangle
  std::vector<Material> materials;          // at least one
  bool has_vertex_normals = false;
  std::size_t source_vertices = 0;
  std::vector<std::string> warnings;  // e.g. missing MTL, replaced by the default material

  std::size_t triangle_count() const { return material_ids.size(); }
  glm::vec3 corner(std::size_t tri, int k) const { return positions[3 * tri + k]; }
  // Unnormalised geometric normal (e1 x e2); zero for a degenerate triangle.
  glm::vec3 geometric_normal(std::size_t tri) const;
  Bounds bounds() const;
  SceneStats stats() const;  // counts degenerate triangles; O(n)
};

// Zero area in single precision: repeated or collinear corners.
bool is_degenerate(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

}  // namespace oqbench
