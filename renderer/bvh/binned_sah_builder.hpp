#pragma once
// Top-down binned SAH construction of a Bvh (Wald 2007, "On fast construction of SAH-based
// bounding volume hierarchies"): per node, the triangle centroids are binned along each axis and
// the plane between two bins with the lowest  SA(B1)|P1| + SA(B2)|P2|  wins; the constant Ct and
// the division by SA(B) are the same for every candidate of a node, so they do not take part.
// Nodes with at most max_leaf_triangles triangles become leaves; every larger node is split
// (so leaf sizes never exceed the limit), by the median when binning cannot separate the
// centroids (all equal, or too close for float bins).
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/scene.hpp"

#include <cstdint>
#include <vector>

namespace oqbench {

// What a builder makes, for Bvh's constructor: the nodes and the reordered triangle array.
struct BvhTree {
  std::vector<BvhNode> nodes;
  std::vector<std::uint32_t> triangle_indices;
};

// Throws std::invalid_argument for max_leaf_triangles < 1 or bins < 2, or more than 2^32 - 2
// triangles. An empty scene gives an empty tree.
BvhTree build_binned_sah(const Scene& scene, const BvhBuildParams& params);

}  // namespace oqbench
