// Structure of the binned SAH Bvh: partition of the triangles over the leaves, boxes, nested
// ranges, links, leaf-size limits, reported statistics and the SAH cost against a median split.
#include "renderer/bvh/bvh.hpp"

#include "renderer/bvh/binned_sah_builder.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace oqbench {
namespace {

// Checks every structural invariant the ground truth and the OQ method rely on.
void expect_valid(const Bvh& bvh, const Scene& scene, const BvhBuildParams& params) {
  const std::size_t n = scene.triangle_count();
  const auto& nodes = bvh.nodes();
  ASSERT_FALSE(nodes.empty());
  ASSERT_EQ(bvh.triangle_indices().size(), n);

  // The reordered array is a permutation of the scene's triangle ids.
  std::vector<std::uint32_t> sorted = bvh.triangle_indices();
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);

  const BvhNode& root = nodes[0];
  EXPECT_EQ(root.parent, -1);
  EXPECT_EQ(root.depth, 0);
  EXPECT_EQ(root.first, 0u);
  EXPECT_EQ(root.last, n - 1);

  std::vector<int> leaf_of_slot(n, -1);
  std::size_t leaves = 0;
  int max_depth = 0;
  std::uint32_t max_leaf = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const BvhNode& node = nodes[i];
    ASSERT_LE(node.first, node.last) << "node " << i;
    ASSERT_LT(node.last, n) << "node " << i;
    max_depth = std::max(max_depth, node.depth);
    // The box holds the node's triangles.
    for (std::uint32_t k = node.first; k <= node.last; ++k) {
      const std::uint32_t tri = bvh.triangle_indices()[k];
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(node.bounds().contains(scene.corner(tri, c))) << "node " << i;
    }
    if (node.leaf()) {
      ++leaves;
      max_leaf = std::max(max_leaf, node.count());
      EXPECT_EQ(node.right, -1);
      EXPECT_EQ(node.axis, -1);
      EXPECT_LE(node.count(), std::uint32_t(params.max_leaf_triangles)) << "leaf " << i;
      for (std::uint32_t k = node.first; k <= node.last; ++k) {
        EXPECT_EQ(leaf_of_slot[k], -1) << "slot " << k << " in two leaves";
        leaf_of_slot[k] = int(i);
      }
      continue;
    }
    // Inner node: larger than a leaf may be, two adjacent children that split its range.
    EXPECT_GT(node.count(), std::uint32_t(params.max_leaf_triangles)) << "node " << i;
    ASSERT_GT(node.left, int(i));
    ASSERT_EQ(node.right, node.left + 1);
    ASSERT_LT(std::size_t(node.right), nodes.size());
    EXPECT_GE(node.axis, 0);
    EXPECT_LE(node.axis, 2);
    const BvhNode& l = nodes[std::size_t(node.left)];
    const BvhNode& r = nodes[std::size_t(node.right)];
    for (const BvhNode* child : {&l, &r}) {
      EXPECT_EQ(child->parent, int(i));
      EXPECT_EQ(child->depth, node.depth + 1);
      EXPECT_TRUE(node.bounds().contains(child->bounds())) << "node " << i;
    }
    EXPECT_EQ(l.first, node.first);
    EXPECT_EQ(l.last + 1, r.first);
    EXPECT_EQ(r.last, node.last);
  }
  for (std::size_t k = 0; k < n; ++k) EXPECT_NE(leaf_of_slot[k], -1) << "slot " << k << " in no leaf";

  EXPECT_EQ(bvh.node_count(), nodes.size());
  EXPECT_EQ(bvh.leaf_count(), leaves);
  EXPECT_EQ(nodes.size(), 2 * leaves - 1);  // a full binary tree
  EXPECT_EQ(bvh.max_depth(), max_depth);
  EXPECT_EQ(bvh.max_leaf_size(), max_leaf);
  EXPECT_GT(bvh.cost(), 0.0);
  EXPECT_GE(bvh.build_ms(), 0.0);
}

// SAH cost of a tree recomputed by recursion from the root (independent of the node order).
double recursive_cost(const Bvh& bvh, int node, double root_area, const BvhBuildParams& p) {
  const BvhNode& n = bvh.node(std::size_t(node));
  const double ratio = root_area > 0 ? double(n.bounds().area()) / root_area : 1.0;
  if (n.leaf()) return p.intersection_cost * double(n.count()) * ratio;
  return p.traversal_cost * ratio + recursive_cost(bvh, n.left, root_area, p) +
         recursive_cost(bvh, n.right, root_area, p);
}

// The SAH cost of an object-median tree (widest centroid axis, same leaf rule): the baseline the
// SAH build must beat.
double median_tree_cost(const Scene& scene, std::vector<std::uint32_t> tris, double root_area,
                        const BvhBuildParams& p) {
  Bounds box, cent;
  for (std::uint32_t t : tris) {
    Bounds tb;
    for (int c = 0; c < 3; ++c) tb.grow(scene.corner(t, c));
    box.grow(tb);
    cent.grow(tb.center());
  }
  const double ratio = double(box.area()) / root_area;
  if (tris.size() <= std::size_t(p.max_leaf_triangles)) return p.intersection_cost * double(tris.size()) * ratio;
  const int a = cent.largest_axis();
  const auto centre = [&](std::uint32_t t) {
    return (std::min({scene.corner(t, 0)[a], scene.corner(t, 1)[a], scene.corner(t, 2)[a]}) +
            std::max({scene.corner(t, 0)[a], scene.corner(t, 1)[a], scene.corner(t, 2)[a]}));
  };
  std::sort(tris.begin(), tris.end(), [&](std::uint32_t x, std::uint32_t y) { return centre(x) < centre(y); });
  const auto mid = tris.begin() + std::ptrdiff_t(tris.size() / 2);
  return p.traversal_cost * ratio + median_tree_cost(scene, {tris.begin(), mid}, root_area, p) +
         median_tree_cost(scene, {mid, tris.end()}, root_area, p);
}

Scene repeated_triangle(int copies) {
  Scene s;
  s.materials.emplace_back();
  for (int i = 0; i < copies; ++i) add_flat_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
  return s;
}

TEST(Bvh, ValidOnProceduralScenesAndLeafSizes) {
  const std::vector<Scene> scenes = {make_random_soup(3000, 1, 0.05f),
                                     make_grid_scene(20),
                                     make_box_room(4.f),
                                     make_uv_sphere(32, 16, glm::vec3(0.f), 1.f),
                                     transformed(make_random_soup(500, 2), 1e6f, glm::vec3(3e6f)),
                                     transformed(make_random_soup(500, 3), 1e-4f, glm::vec3(1e-4f))};
  for (const Scene& scene : scenes) {
    for (int leaf : {1, 2, 4, 8, 64}) {
      SCOPED_TRACE(scene.name + " leaf " + std::to_string(leaf));
      BvhBuildParams p;
      p.max_leaf_triangles = leaf;
      const Bvh bvh = Bvh::build(scene, p);
      expect_valid(bvh, scene, p);
      EXPECT_NEAR(bvh.cost(), recursive_cost(bvh, 0, double(bvh.root().bounds().area()), p), 1e-9 * bvh.cost());
    }
  }
}

TEST(Bvh, LeafSizeOneGivesOneTrianglePerLeaf) {
  const Scene scene = make_random_soup(777, 4);
  BvhBuildParams p;
  p.max_leaf_triangles = 1;
  const Bvh bvh = Bvh::build(scene, p);
  expect_valid(bvh, scene, p);
  EXPECT_EQ(bvh.leaf_count(), scene.triangle_count());
  EXPECT_EQ(bvh.max_leaf_size(), 1u);
}

// leaf_of_triangle maps every scene triangle to the one leaf whose slots hold it.
TEST(Bvh, LeafOfTriangleIsTheLeafHoldingIt) {
  const Scene scene = make_grid_scene(6);
  BvhBuildParams p;
  p.max_leaf_triangles = 4;
  const Bvh bvh = Bvh::build(scene, p);
  const std::vector<std::int32_t> leaf = bvh.leaf_of_triangle();
  ASSERT_EQ(leaf.size(), scene.triangle_count());
  for (std::size_t t = 0; t < leaf.size(); ++t) {
    ASSERT_GE(leaf[t], 0) << t;
    const BvhNode& n = bvh.node(std::size_t(leaf[t]));
    EXPECT_TRUE(n.leaf()) << t;
    const auto first = bvh.triangle_indices().begin() + n.first, last = bvh.triangle_indices().begin() + n.last + 1;
    EXPECT_NE(std::find(first, last, std::uint32_t(t)), last) << t;
  }
}

TEST(Bvh, LeafLargerThanSceneMakesTheRootALeaf) {
  const Scene scene = make_random_soup(100, 5);
  for (int leaf : {100, 101, 1 << 20}) {
    BvhBuildParams p;
    p.max_leaf_triangles = leaf;
    const Bvh bvh = Bvh::build(scene, p);
    expect_valid(bvh, scene, p);
    ASSERT_EQ(bvh.node_count(), 1u);
    EXPECT_TRUE(bvh.root().leaf());
    EXPECT_EQ(bvh.root().count(), 100u);
    EXPECT_EQ(bvh.max_depth(), 0);
  }
}

TEST(Bvh, EqualCentroidsAreSplitByTheMedian) {
  const Scene scene = repeated_triangle(100);
  BvhBuildParams p;
  p.max_leaf_triangles = 3;
  const Bvh bvh = Bvh::build(scene, p);
  expect_valid(bvh, scene, p);
  EXPECT_LE(bvh.max_depth(), 6);  // halving 100 down to <= 3
}

TEST(Bvh, DegenerateTrianglesAndPointScenes) {
  Scene points;  // every triangle collapsed onto one of two points: zero-area root box
  points.materials.emplace_back();
  for (int i = 0; i < 50; ++i) {
    const glm::vec3 p(float(i % 2), 0.f, 0.f);
    add_flat_triangle(points, p, p, p, 0);
  }
  BvhBuildParams p;
  p.max_leaf_triangles = 2;
  const Bvh bvh = Bvh::build(points, p);
  expect_valid(bvh, points, p);
  // Zero-area root: every node counts with ratio 1.
  EXPECT_NEAR(bvh.cost(), double(bvh.node_count() - bvh.leaf_count()) + 50.0, 1e-9);

  const Scene soup = make_random_soup(1000, 6, 0.5f);
  const Bvh b2 = Bvh::build(soup, p);
  expect_valid(b2, soup, p);
}

TEST(Bvh, SahBeatsMedianSplitOnRandomScenes) {
  for (std::uint32_t seed : {11u, 12u, 13u}) {
    const Scene scene = make_random_soup(2000, seed, 0.01f);
    for (int leaf : {1, 4, 16}) {
      BvhBuildParams p;
      p.max_leaf_triangles = leaf;
      const Bvh bvh = Bvh::build(scene, p);
      std::vector<std::uint32_t> all(scene.triangle_count());
      std::iota(all.begin(), all.end(), 0u);
      const double median = median_tree_cost(scene, all, double(scene.bounds().area()), p);
      EXPECT_GT(bvh.cost(), 0.0);
      EXPECT_LT(bvh.cost(), median) << "seed " << seed << " leaf " << leaf;
    }
  }
}

TEST(Bvh, TwoBinsAndCostsAreHonoured) {
  const Scene scene = make_random_soup(1500, 7);
  BvhBuildParams p;
  p.bins = 2;
  p.traversal_cost = 3.f;
  p.intersection_cost = 0.5f;
  const Bvh bvh = Bvh::build(scene, p);
  expect_valid(bvh, scene, p);
  EXPECT_NEAR(bvh.cost(), recursive_cost(bvh, 0, double(bvh.root().bounds().area()), p), 1e-9 * bvh.cost());
}

TEST(Bvh, EmptySceneHasNoNodes) {
  const Bvh bvh = Bvh::build(Scene{});
  EXPECT_TRUE(bvh.empty());
  EXPECT_EQ(bvh.node_count(), 0u);
  EXPECT_EQ(bvh.cost(), 0.0);
}

TEST(Bvh, RejectsBadParameters) {
  const Scene scene = make_random_soup(10, 8);
  BvhBuildParams p;
  p.max_leaf_triangles = 0;
  EXPECT_THROW(Bvh::build(scene, p), std::invalid_argument);
  p = {};
  p.bins = 1;
  EXPECT_THROW(Bvh::build(scene, p), std::invalid_argument);
}

// A Bvh is its builder's tree: constructed from build_binned_sah's nodes and triangle order, it
// holds them as they are and measures the same figures as Bvh::build (which also times the build).
TEST(Bvh, IsTheBuildersTree) {
  const Scene scene = make_random_soup(300, 4);
  BvhBuildParams p;
  p.max_leaf_triangles = 3;
  const Bvh built = Bvh::build(scene, p);
  BvhTree tree = build_binned_sah(scene, p);
  ASSERT_EQ(tree.nodes.size(), built.node_count());
  EXPECT_EQ(std::memcmp(tree.nodes.data(), built.nodes().data(), tree.nodes.size() * sizeof(BvhNode)), 0);
  EXPECT_EQ(tree.triangle_indices, built.triangle_indices());
  const Bvh from(std::move(tree.nodes), std::move(tree.triangle_indices), p);
  expect_valid(from, scene, p);
  EXPECT_EQ(from.leaf_count(), built.leaf_count());
  EXPECT_EQ(from.max_depth(), built.max_depth());
  EXPECT_EQ(from.max_leaf_size(), built.max_leaf_size());
  EXPECT_EQ(from.cost(), built.cost());
  EXPECT_EQ(from.build_ms(), 0.0);
  EXPECT_GT(built.build_ms(), 0.0);
  EXPECT_TRUE(build_binned_sah(Scene{}, p).nodes.empty());
}

TEST(Bvh, BuildInfoReportsTheTree) {
  const Scene scene = make_random_soup(400, 9);
  const Bvh bvh = Bvh::build(scene);
  const auto info = bvh.build_info();
  EXPECT_EQ(info.at("bvh_nodes"), double(bvh.node_count()));
  EXPECT_EQ(info.at("bvh_leaves"), double(bvh.leaf_count()));
  EXPECT_EQ(info.at("bvh_max_depth"), double(bvh.max_depth()));
  EXPECT_EQ(info.at("bvh_sah_cost"), bvh.cost());
  EXPECT_EQ(info.at("bvh_max_leaf_triangles"), 8.0);
  EXPECT_TRUE(info.count("bvh_build_ms"));
}

}  // namespace
}  // namespace oqbench
