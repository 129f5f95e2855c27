#pragma once
// A bounding volume hierarchy over the Scene's triangles, built top-down with the binned surface
// area heuristic. Shared by the ground truth (reference/truth_caster) and the OQ method, which
// uploads nodes() and triangle_indices() to the GPU as they are: BvhNode is a 64-byte,
// std430-compatible record (four 16-byte rows, no implicit padding).
//
// Every node, inner or leaf, owns the range first..last (inclusive) of ONE reordered triangle
// array: triangle_indices()[k] for k in first..last are the Scene triangle ids below the node, and
// a node's two children own contiguous sub-ranges of it (left: first..m, right: m+1..last), so any
// node can be rendered as one range. Node 0 is the root; the two children of a node are always
// adjacent (right == left + 1). An empty scene has no nodes.
#include "renderer/core/bounds.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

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

struct BvhNode {
  glm::vec3 lo{0.f};        // box of the node's triangles
  std::uint32_t first = 0;  // first slot in triangle_indices()
  glm::vec3 hi{0.f};
  std::uint32_t last = 0;  // last slot in triangle_indices() (inclusive)
  std::int32_t left = -1;  // children (-1 for a leaf); right == left + 1
  std::int32_t right = -1;
  std::int32_t parent = -1;          // -1 for the root
  std::int32_t depth = 0;            // root = 0
  std::int32_t axis = -1;            // split axis 0/1/2 of an inner node, -1 for a leaf
  std::uint32_t pad[3] = {0, 0, 0};  // keeps the record 64 bytes (std430 row)

  bool leaf() const { return left < 0; }
  std::uint32_t count() const { return last - first + 1; }
  Bounds bounds() const { return Bounds{lo, hi}; }
};
static_assert(sizeof(BvhNode) == 64, "BvhNode is uploaded to the GPU as four 16-byte rows");

class Bvh {
 public:
  Bvh() = default;
  // Throws std::invalid_argument for max_leaf_triangles < 1 or bins < 2.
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
  friend class BinnedSahBuilder;
  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> triangle_indices_;
  BvhBuildParams params_;
  std::size_t leaf_count_ = 0;
  int max_depth_ = 0;
  std::uint32_t max_leaf_size_ = 0;
  double sah_cost_ = 0.0;
  double build_ms_ = 0.0;
};

// SAH cost of a tree: sum over inner nodes of Ct * SA(n)/SA(root) plus sum over leaves of
// Ci * |n| * SA(n)/SA(root). When the root box has zero area (all triangles on one point or
// line) every ratio is taken as 1. 0 for an empty tree.
double sah_cost(const std::vector<BvhNode>& nodes, float traversal_cost, float intersection_cost);

}  // namespace oqbench
