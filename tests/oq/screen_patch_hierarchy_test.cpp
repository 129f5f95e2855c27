#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace oqbench::oq {
namespace {

// Every pixel lies in exactly one leaf, and every inner patch is the union of its children.
void expect_partition(const ScreenPatchHierarchy& sph) {
  std::vector<int> cover(std::size_t(sph.width()) * std::size_t(sph.height()), 0);
  for (std::uint32_t i : sph.leaves()) {
    const ScreenPatch& p = sph.patch(i);
    ASSERT_FALSE(p.empty());
    for (int y = p.y0; y < p.y1; ++y)
      for (int x = p.x0; x < p.x1; ++x) ++cover[std::size_t(y) * std::size_t(sph.width()) + std::size_t(x)];
  }
  for (int c : cover) ASSERT_EQ(c, 1);
  for (std::size_t i = 0; i < sph.size(); ++i) {
    const ScreenPatch& p = sph.patch(i);
    if (p.empty() || sph.is_leaf(i)) continue;
    const auto ch = sph.children(i);
    ASSERT_GE(ch.count, 1);
    std::int64_t pixels = 0;
    for (int k = 0; k < ch.count; ++k) {
      const std::uint32_t c = ch.index[std::size_t(k)];
      EXPECT_GE(c, ScreenPatchHierarchy::first_child(i));
      EXPECT_LE(c, ScreenPatchHierarchy::first_child(i) + 3);
      EXPECT_EQ(ScreenPatchHierarchy::parent(c), i);
      EXPECT_EQ(sph.level(c), sph.level(i) + 1);
      const ScreenPatch& q = sph.patch(c);
      EXPECT_TRUE(q.x0 >= p.x0 && q.x1 <= p.x1 && q.y0 >= p.y0 && q.y1 <= p.y1);
      pixels += q.pixels();
    }
    EXPECT_EQ(pixels, p.pixels());
  }
}

TEST(ScreenPatchHierarchy, PartitionsAnyResolution) {
  const int sizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {3, 5}, {64, 48}, {100, 37}, {160, 120}, {33, 2}};
  for (const auto& s : sizes)
    for (int depth = 0; depth <= 7; ++depth) {
      SCOPED_TRACE(testing::Message() << s[0] << "x" << s[1] << " depth " << depth);
      ScreenPatchHierarchy sph(s[0], s[1], depth);
      expect_partition(sph);
      EXPECT_LE(sph.depth(), depth);
    }
}

TEST(ScreenPatchHierarchy, RootAndChildIndexing) {
  ScreenPatchHierarchy sph(64, 48, 2);
  EXPECT_EQ(sph.patch(0).x1, 64);
  EXPECT_EQ(sph.patch(0).y1, 48);
  EXPECT_EQ(sph.depth(), 2);
  EXPECT_EQ(sph.size(), 1u + 4u + 16u);
  // Children of the root: quarters in the order top-left, top-right, bottom-left, bottom-right.
  EXPECT_EQ(sph.patch(1).x1, 32);
  EXPECT_EQ(sph.patch(1).y1, 24);
  EXPECT_EQ(sph.patch(2).x0, 32);
  EXPECT_EQ(sph.patch(3).y0, 24);
  EXPECT_EQ(sph.patch(4).x0, 32);
  EXPECT_EQ(sph.patch(4).y0, 24);
  EXPECT_EQ(sph.leaves().size(), 16u);
  for (std::uint32_t i : sph.leaves()) EXPECT_EQ(sph.patch(i).pixels(), 16 * 12);
}

TEST(ScreenPatchHierarchy, DepthBeyondResolutionIsClamped) {
  ScreenPatchHierarchy sph(8, 8, 12);
  EXPECT_EQ(sph.requested_depth(), 12);
  EXPECT_EQ(sph.depth(), 3);
  for (std::uint32_t i : sph.leaves()) EXPECT_EQ(sph.patch(i).pixels(), 1);
  EXPECT_EQ(sph.leaves().size(), 64u);
  ScreenPatchHierarchy odd(5, 3, 16);  // 3 levels make single pixels of 5 columns
  EXPECT_EQ(odd.depth(), 3);
  for (std::uint32_t i : odd.leaves()) EXPECT_EQ(odd.patch(i).pixels(), 1);
  expect_partition(odd);
}

TEST(ScreenPatchHierarchy, ResolutionSmallerThanLeafPatchesSkipsEmpty) {
  ScreenPatchHierarchy sph(2, 1, 4);
  const auto ch = sph.children(0);
  EXPECT_EQ(ch.count, 2);  // the two lower quarters of a 2x1 image are empty
  EXPECT_EQ(sph.leaves().size(), 2u);
  expect_partition(sph);
}

TEST(ScreenPatchHierarchy, MinimumPatchPixels) {
  ScreenPatchHierarchy sph(160, 120, 8, 300);
  expect_partition(sph);
  for (std::size_t i = 0; i < sph.size(); ++i) {
    if (sph.patch(i).empty()) continue;
    if (sph.is_leaf(i)) {
      if (sph.level(i) < 8) {
        EXPECT_LT(sph.patch(i).pixels(), 4 * 300);
      }
    } else {
      EXPECT_GE(sph.patch(i).pixels(), 4 * 300);
    }
  }
  EXPECT_EQ(sph.depth(), 3);  // 40x30 = 1200 pixels still split; 20x15 = 300 do not
}

TEST(ScreenPatchHierarchy, RejectsBadArguments) {
  EXPECT_THROW(ScreenPatchHierarchy(0, 5, 3), std::invalid_argument);
  EXPECT_THROW(ScreenPatchHierarchy(5, -1, 3), std::invalid_argument);
  EXPECT_THROW(ScreenPatchHierarchy(5, 5, -1), std::invalid_argument);
  EXPECT_THROW(ScreenPatchHierarchy(5, 5, ScreenPatchHierarchy::kMaxDepth + 1), std::invalid_argument);
  EXPECT_THROW(ScreenPatchHierarchy(5, 5, 3, -2), std::invalid_argument);
}

}  // namespace
}  // namespace oqbench::oq
