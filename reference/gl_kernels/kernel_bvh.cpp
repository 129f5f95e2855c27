#include "reference/gl_kernels/kernel_bvh.hpp"

namespace oqbench::gl_kernels {

namespace {

struct Layout {
  const Bvh& bvh;
  const Scene& scene;
  KernelBvh& out;
  std::vector<std::int32_t> inner_index;  // Bvh node -> KernelNode index (inner nodes)

  // The records of leaf `n`, then its end-of-leaf record; returns ~(its first record).
  std::int32_t add_leaf(const BvhNode& n) {
    const auto first = std::int32_t(out.triangles.size());
    for (std::uint32_t k = n.first; k <= n.last; ++k)
      out.triangles.push_back(gpu_triangle(scene, bvh.triangle_indices()[k]));
    GpuTriangle end{};
    end.id = kEndOfLeaf;
    out.triangles.push_back(end);
    return ~first;
  }

  std::int32_t reference(std::int32_t bvh_node) {
    const BvhNode& n = bvh.node(std::size_t(bvh_node));
    return n.leaf() ? add_leaf(n) : inner_index[std::size_t(bvh_node)];
  }
};

}  // namespace

KernelBvh KernelBvh::from(const Bvh& bvh, const Scene& scene) {
  KernelBvh out;
  if (bvh.empty()) return out;
  out.empty = false;
  out.root_bounds = bvh.root().bounds();
  Layout layout{bvh, scene, out, std::vector<std::int32_t>(bvh.node_count(), -1)};
  // Inner nodes numbered in Bvh order (the root first), then filled in that order: leaves' records
  // follow the order in which their parents are laid out.
  std::int32_t inner = 0;
  for (std::size_t i = 0; i < bvh.node_count(); ++i)
    if (!bvh.node(i).leaf()) layout.inner_index[i] = inner++;
  if (bvh.root().leaf()) {
    out.root = layout.add_leaf(bvh.root());
    return out;
  }
  out.nodes.resize(std::size_t(inner));
  for (std::size_t i = 0; i < bvh.node_count(); ++i) {
    const BvhNode& n = bvh.node(i);
    if (n.leaf()) continue;
    KernelNode& k = out.nodes[std::size_t(layout.inner_index[i])];
    const BvhNode& l = bvh.node(std::size_t(n.left));
    const BvhNode& r = bvh.node(std::size_t(n.right));
    k.lo0 = l.lo;
    k.hi0 = l.hi;
    k.lo1 = r.lo;
    k.hi1 = r.hi;
    k.child0 = layout.reference(n.left);
    k.child1 = layout.reference(n.right);
    k.pad0 = k.pad1 = 0;
  }
  return out;
}

}  // namespace oqbench::gl_kernels
