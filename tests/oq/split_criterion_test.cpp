#include "renderer/oq/pairing/split_criterion.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

BvhNode node(glm::vec3 lo, glm::vec3 hi, bool leaf) {
  BvhNode n;
  n.lo = lo;
  n.hi = hi;
  n.left = leaf ? -1 : 1;
  n.right = leaf ? -1 : 2;
  return n;
}

TEST(SplitCriterion, Names) {
  EXPECT_EQ(parse_split_criterion("relative_area"), SplitCriterion::RelativeArea);
  EXPECT_EQ(parse_split_criterion("first_sph"), SplitCriterion::FirstSph);
  EXPECT_FALSE(parse_split_criterion("firstsph"));
  EXPECT_EQ(split_criterion_name(SplitCriterion::FirstSph), "first_sph");
}

TEST(SplitCriterion, TerminationAndFallbacks) {
  ScreenPatchHierarchy sph(64, 64, 2);
  const BvhNode inner = node({0, 0, 0}, {1, 1, 1}, false), leaf = node({0, 0, 0}, {1, 1, 1}, true);
  const float root = 6.f;
  const std::size_t patch_leaf = sph.leaves().front();
  for (auto c : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph}) {
    EXPECT_EQ(choose_split(c, leaf, root, sph, patch_leaf), SplitChoice::None);
    EXPECT_EQ(choose_split(c, leaf, root, sph, 0), SplitChoice::Sph);
    EXPECT_EQ(choose_split(c, inner, root, sph, patch_leaf), SplitChoice::Bvh);
  }
  EXPECT_EQ(choose_split(SplitCriterion::FirstSph, inner, root, sph, 0), SplitChoice::Sph);
}

TEST(SplitCriterion, RelativeAreaSplitsTheRelativelyLarger) {
  ScreenPatchHierarchy sph(64, 64, 3);
  const float root = 6.f;  // unit cube
  // Box of relative area 1/2 against the root patch (1) and a depth-1 patch (1/4).
  const BvhNode half = node({0, 0, 0}, {1, 1, 0.25f}, false);  // SA = 2 (1 + .25 + .25) = 3
  EXPECT_EQ(choose_split(SplitCriterion::RelativeArea, half, root, sph, 0), SplitChoice::Sph);
  EXPECT_EQ(choose_split(SplitCriterion::RelativeArea, half, root, sph, 1), SplitChoice::Bvh);
  // Equal relative sizes split the BVH (the root pair starts in the BVH).
  const BvhNode whole = node({0, 0, 0}, {1, 1, 1}, false);
  EXPECT_EQ(choose_split(SplitCriterion::RelativeArea, whole, root, sph, 0), SplitChoice::Bvh);
  // A root box without area counts every box as relative area 1.
  EXPECT_EQ(choose_split(SplitCriterion::RelativeArea, whole, 0.f, sph, 1), SplitChoice::Bvh);
}

}  // namespace
}  // namespace oqbench::oq
