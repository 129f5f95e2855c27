#pragma once
// A bounding volume hierarchy over the Scene's triangles, built top-down with the binned surface
// area heuristic (renderer/bvh/binned_sah_builder.hpp). Shared by the ground truth
// (reference/truth_caster) and the OQ method, which uploads nodes() and triangle_indices() to the
// GPU as they are: BvhNode's record is GpuBvhNode, defined once for C++ and the shaders
// (renderer/shaders/bvh_node.glsl: 64 bytes, four std430 rows, no implicit padding).
//
// Every node, inner or leaf, owns the range first..last (inclusive) of ONE reordered triangle
// array: triangle_indices()[k] for k in first..last are the Scene triangle ids below the node, and
// a node's two children own contiguous sub-ranges of it (left: first..m, right: m+1..last), so any
// node can be rendered as one range. Node 0 is the root; the two children of a node are always
// adjacent (right == left + 1). An empty scene has no nodes.
#include "renderer/core/bounds.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/shaders/bvh_node.glsl"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace oqbench {

struct BvhBuildParams {
  int max_leaf_triangles = 8;     // nodes with at most this many triangles become leaves (>= 1)
  int bins = 32;                  // SAH bins per axis (>= 2)
  float traversal_cost = 1.f;     // Ct
  float intersection_cost = 1.f;  // Ci
};

// A node: its fields are GpuBvhNode's (box lo/hi, triangle slots first..last, left/right children,
// parent, depth, split axis).
struct BvhNode : bvh_layout::GpuBvhNode {
  bool leaf() const { return left < 0; }
  std::uint32_t count() const { return last - first + 1; }
  Bounds bounds() const { return Bounds{lo, hi}; }
};
// As std430 lays out the GLSL struct: {vec3 lo; uint first}, {vec3 hi; uint last},
// {int left, right, parent, depth}, {int axis; uint pad0, pad1, pad2}.
static_assert(sizeof(int) == 4 && sizeof(BvhNode) == 64, "BvhNode is uploaded to the GPU as four 16-byte rows");
using bvh_layout::GpuTriangle;
static_assert(sizeof(GpuTriangle) == 48, "three 16-byte rows, as std430 lays out the GLSL struct");
static_assert(offsetof(GpuTriangle, a) == 0 && offsetof(GpuTriangle, id) == 12 && offsetof(GpuTriangle, b) == 16 &&
              offsetof(GpuTriangle, degenerate) == 28 && offsetof(GpuTriangle, c) == 32 &&
              offsetof(GpuTriangle, pad) == 44);
static_assert(offsetof(BvhNode, lo) == 0 && offsetof(BvhNode, first) == 12 && offsetof(BvhNode, hi) == 16 &&
              offsetof(BvhNode, last) == 28 && offsetof(BvhNode, left) == 32 && offsetof(BvhNode, right) == 36 &&
              offsetof(BvhNode, parent) == 40 && offsetof(BvhNode, depth) == 44 && offsetof(BvhNode, axis) == 48 &&
              offsetof(BvhNode, pad0) == 52 && offsetof(BvhNode, pad2) == 60);

class Bvh {
 public:
  Bvh() = default;
  // The tree a builder made: `nodes` (node 0 the root, children adjacent, each node's slots a
  // sub-range of its parent's) over the reordered triangle array `triangle_indices`, built with
  // `params`; the figures (leaves, depth, SAH cost) are measured here, the build time is 0.
  Bvh(std::vector<BvhNode> nodes, std::vector<std::uint32_t> triangle_indices, const BvhBuildParams& params);
  // Builds with the binned SAH (build_binned_sah) and times it. Throws std::invalid_argument for
  // max_leaf_triangles < 1 or bins < 2.
  static Bvh build(const Scene& scene, const BvhBuildParams& params = {});

  bool empty() const { return nodes_.empty(); }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  const BvhNode& node(std::size_t i) const { return nodes_[i]; }
  const BvhNode& root() const { return nodes_.front(); }
  // Slot k -> Scene triangle id; every triangle appears exactly once.
  const std::vector<std::uint32_t>& triangle_indices() const { return triangle_indices_; }
  // Scene triangle id -> index of the leaf node holding it (-1 for ids no leaf holds).
  std::vector<std::int32_t> leaf_of_triangle() const;
  const BvhBuildParams& params() const { return params_; }

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t leaf_count() const { return leaf_count_; }
  int max_depth() const { return max_depth_; }
  std::uint32_t max_leaf_size() const { return max_leaf_size_; }  // largest leaf actually built
  // SAH cost of the whole tree (see sah_cost()).
  double cost() const { return sah_cost_; }
  double build_ms() const { return build_ms_; }
  // For run.json: bvh_nodes, bvh_leaves, bvh_max_depth, bvh_max_leaf_size, bvh_sah_cost,
  // bvh_build_ms, bvh_max_leaf_triangles, bvh_bins.
  std::map<std::string, double> build_info() const;

 private:
  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> triangle_indices_;
  BvhBuildParams params_;
  std::size_t leaf_count_ = 0;
  int max_depth_ = 0;
  std::uint32_t max_leaf_size_ = 0;
  double sah_cost_ = 0.0;
  double build_ms_ = 0.0;
};

// Scene triangle `id` as the GPU reads it (corners, id, the degenerate flag).
GpuTriangle gpu_triangle(const Scene& scene, std::uint32_t id);

// SAH cost of a tree: sum over inner nodes of Ct * SA(n)/SA(root) plus sum over leaves of
// Ci * |n| * SA(n)/SA(root). When the root box has zero area (all triangles on one point or
// line) every ratio is taken as 1. 0 for an empty tree.
double sah_cost(const std::vector<BvhNode>& nodes, float traversal_cost, float intersection_cost);

}  // namespace oqbench
