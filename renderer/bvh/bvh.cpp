#include "renderer/bvh/bvh.hpp"

#include "renderer/bvh/binned_sah_builder.hpp"
#include "renderer/core/stopwatch.hpp"

#include <algorithm>
#include <utility>

namespace oqbench {

Bvh::Bvh(std::vector<BvhNode> nodes, std::vector<std::uint32_t> triangle_indices, const BvhBuildParams& params)
    : nodes_(std::move(nodes)), triangle_indices_(std::move(triangle_indices)), params_(params) {
  for (const BvhNode& node : nodes_) {
    max_depth_ = std::max(max_depth_, node.depth);
    if (!node.leaf()) continue;
    ++leaf_count_;
    max_leaf_size_ = std::max(max_leaf_size_, node.count());
  }
  sah_cost_ = sah_cost(nodes_, params_.traversal_cost, params_.intersection_cost);
}

Bvh Bvh::build(const Scene& scene, const BvhBuildParams& params) {
  const Stopwatch start;
  BvhTree tree = build_binned_sah(scene, params);
  Bvh bvh(std::move(tree.nodes), std::move(tree.triangle_indices), params);
  if (!bvh.empty()) bvh.build_ms_ = start.ms();  // an empty scene takes no build time
  return bvh;
}

GpuTriangle gpu_triangle(const Scene& scene, std::uint32_t id) {
  GpuTriangle t;
  t.a = scene.corner(id, 0);
  t.b = scene.corner(id, 1);
  t.c = scene.corner(id, 2);
  t.id = id;
  t.degenerate = is_degenerate(t.a, t.b, t.c) ? 1u : 0u;
  t.pad = 0;
  return t;
}

double sah_cost(const std::vector<BvhNode>& nodes, float traversal_cost, float intersection_cost) {
  if (nodes.empty()) return 0.0;
  const double root_area = double(nodes.front().bounds().area());
  double cost = 0.0;
  for (const BvhNode& node : nodes) {
    const double ratio = root_area > 0.0 ? double(node.bounds().area()) / root_area : 1.0;
    cost += node.leaf() ? double(intersection_cost) * double(node.count()) * ratio : double(traversal_cost) * ratio;
  }
  return cost;
}

std::vector<std::int32_t> Bvh::leaf_of_triangle() const {
  std::vector<std::int32_t> out;
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    const BvhNode& node = nodes_[n];
    if (!node.leaf()) continue;
    for (std::uint32_t k = node.first; k <= node.last && k < triangle_indices_.size(); ++k) {
      const std::uint32_t tri = triangle_indices_[k];
      if (tri >= out.size()) out.resize(std::size_t(tri) + 1, -1);
      out[tri] = std::int32_t(n);
    }
  }
  return out;
}

std::map<std::string, double> Bvh::build_info() const {
  return {
      {"bvh_nodes", double(node_count())},
      {"bvh_leaves", double(leaf_count())},
      {"bvh_max_depth", double(max_depth())},
      {"bvh_max_leaf_size", double(max_leaf_size())},
      {"bvh_sah_cost", cost()},
      {"bvh_build_ms", build_ms()},
      {"bvh_max_leaf_triangles", double(params_.max_leaf_triangles)},
      {"bvh_bins", double(params_.bins)},
  };
}

}  // namespace oqbench
