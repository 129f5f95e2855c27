#pragma once
// The Bvh as the GL traversal kernels read it (kernel_layout.glsl): the inner nodes as KernelNode,
// both children's boxes in the parent (64 bytes, as in Aila and Laine's framework), and the
// triangles as GpuTriangle in the Bvh's slot order, each leaf's records followed by an end-of-leaf
// record (the framework's sentinel-terminated leaves). The same binned-SAH tree as truth's and the
// OQ method's (renderer/bvh), laid out anew; nothing of the tree changes.
#include "reference/gl_kernels/kernel_layout.glsl"
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace oqbench::gl_kernels {

using kernel_layout::KernelNode;
static_assert(sizeof(KernelNode) == 64, "four 16-byte rows, as std430 lays out the GLSL struct");
static_assert(offsetof(KernelNode, lo0) == 0 && offsetof(KernelNode, child0) == 12 && offsetof(KernelNode, hi0) == 16 &&
              offsetof(KernelNode, child1) == 28 && offsetof(KernelNode, lo1) == 32 &&
              offsetof(KernelNode, pad0) == 44 && offsetof(KernelNode, hi1) == 48 && offsetof(KernelNode, pad1) == 60);
// The results download as they are.
static_assert(sizeof(Hit) == 16 && offsetof(Hit, t) == 0 && offsetof(Hit, prim) == 4 && offsetof(Hit, u) == 8 &&
              offsetof(Hit, v) == 12);
static_assert(sizeof(Ray) == 32 && offsetof(Ray, tnear) == 12 && offsetof(Ray, dir) == 16 && offsetof(Ray, tfar) == 28);

inline constexpr std::uint32_t kEndOfLeaf = 0xFFFFFFFFu;

struct KernelBvh {
  std::vector<KernelNode> nodes;       // the inner nodes; nodes[0] the root (none when it is a leaf)
  std::vector<GpuTriangle> triangles;  // leaves in Bvh slot order, each ended by an end-of-leaf record
  std::int32_t root = 0;               // 0, or for a root that is a leaf ~(its first record)
  Bounds root_bounds;                  // empty for an empty scene
  bool empty = true;                   // no triangles: nothing is traversed

  // Lays out `bvh` (built over `scene`).
  static KernelBvh from(const Bvh& bvh, const Scene& scene);
  std::size_t bytes() const { return nodes.size() * sizeof(KernelNode) + triangles.size() * sizeof(GpuTriangle); }
};

}  // namespace oqbench::gl_kernels
