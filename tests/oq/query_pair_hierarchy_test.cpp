#include "renderer/oq/pairing/query_pair_hierarchy.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace oqbench::oq {
namespace {

TEST(QueryPairHierarchy, StartsWithTheInvisibleRootPair) {
  QueryPairHierarchy h(0, 0);
  EXPECT_EQ(h.pair_count(), 1u);
  EXPECT_EQ(h.leaf_count(), 1u);
  EXPECT_TRUE(h.pair(h.root()).leaf());
  EXPECT_FALSE(h.pair(h.root()).visible);
}

TEST(QueryPairHierarchy, AddRemoveAndReuse) {
  QueryPairHierarchy h;
  const auto a = h.add_child(0, 1, 0);
  const auto b = h.add_child(0, 2, 0);
  EXPECT_EQ(h.pair(a).depth, 1);
  EXPECT_EQ(h.pair(a).parent, 0);
  EXPECT_EQ(h.pair(0).child_count, 2);
  for (int k = 1; k <= 4; ++k) h.add_child(a, 1, k);  // an SPH split of a
  EXPECT_THROW(h.add_child(a, 1, 5), std::logic_error);
  EXPECT_EQ(h.pair_count(), 7u);
  EXPECT_EQ(h.leaf_count(), 5u);
  // Depth-first leaves, children in order.
  const auto leaves = h.leaves();
  ASSERT_EQ(leaves.size(), 5u);
  EXPECT_EQ(h.pair(leaves[0]).patch, 1);
  EXPECT_EQ(leaves[4], b);
  h.remove_children(0);
  EXPECT_EQ(h.pair_count(), 1u);
  EXPECT_TRUE(h.pair(0).leaf());
  const std::size_t cap = h.capacity();
  h.add_child(0, 1, 0);
  h.add_child(0, 2, 0);
  EXPECT_EQ(h.capacity(), cap);  // storage reused from the free list
  h.reset();
  EXPECT_EQ(h.pair_count(), 1u);
}

}  // namespace
}  // namespace oqbench::oq
