#pragma once
// The scene as the pair shaders read it: the BVH nodes (BvhNode as is, at NODE_BINDING) and the
// triangles in the BVH's reordered order with their Scene ids and a degenerate flag (GpuTriangle,
// at TRIANGLE_BINDING; renderer/oq/passes/pair_layout.hpp).
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/gl/gl_buffer.hpp"

#include <cstdint>

namespace oqbench::oq {

class OqGpuScene {
 public:
  OqGpuScene(const Scene& scene, const Bvh& bvh);
  void bind() const;  // at NODE_BINDING and TRIANGLE_BINDING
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
