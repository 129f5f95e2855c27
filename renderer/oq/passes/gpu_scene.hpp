#pragma once
// The scene as the pair shaders read it: the BVH nodes (BvhNode as is, binding 0) and the
// triangles in the BVH's reordered order with their Scene ids and a degenerate flag (binding 1).
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/gl/gl_buffer.hpp"

#include <cstdint>

namespace oqbench::oq {

// One triangle slot as in pair_common.glsl (std430: three 16-byte rows).
struct GpuTriangle {
  glm::vec3 a;
  std::uint32_t id;
  glm::vec3 b;
  std::uint32_t degenerate;
  glm::vec3 c;
  std::uint32_t pad;
};
static_assert(sizeof(GpuTriangle) == 48);

class OqGpuScene {
 public:
  OqGpuScene(const Scene& scene, const Bvh& bvh);
  void bind() const;  // SSBO bindings 0 and 1
  std::size_t node_count() const { return node_count_; }
  std::size_t triangle_count() const { return triangle_count_; }
  std::size_t bytes() const { return nodes_.size() + triangles_.size(); }

 private:
  GlBuffer nodes_;
  GlBuffer triangles_;
  std::size_t node_count_ = 0;
  std::size_t triangle_count_ = 0;
};

}  // namespace oqbench::oq
