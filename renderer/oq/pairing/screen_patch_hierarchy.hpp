#pragma once
// The screen patch hierarchy (SPH): a complete quadtree of pixel rectangles over the image, stored
// in one array; patch i has its children at 4i+1 .. 4i+4 (thesis, chapter 5). Every split halves
// both axes (the first half gets the extra pixel of an odd size), so on any resolution some
// children are empty (a 1-pixel-wide patch has two empty children); callers skip empty patches.
//
// Pixel coordinates are image coordinates: x to the right, y = 0 the TOP row, as in RayImage and
// PinholeCamera. The GL passes of the OQ method use the same orientation for their framebuffers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace oqbench::oq {

// Half-open pixel rectangle [x0, x1) x [y0, y1).
struct ScreenPatch {
  std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  std::int64_t pixels() const { return std::int64_t(width()) * std::int64_t(height()); }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

class ScreenPatchHierarchy {
 public:
  // Largest depth accepted from a config (deeper levels could never be used: 2^16 pixels).
  static constexpr int kMaxDepth = 16;

  ScreenPatchHierarchy() = default;
  // A patch is a leaf when it is at `max_depth`, has a single pixel, or has fewer than
  // 4 * min_patch_pixels pixels (its children would average fewer than min_patch_pixels; 0 = no
  // pixel limit). Depths beyond what the resolution allows are clamped (see depth()).
  // Throws std::invalid_argument for width or height < 1, max_depth outside [0, kMaxDepth] or
  // min_patch_pixels < 0.
  ScreenPatchHierarchy(int width, int height, int max_depth, int min_patch_pixels = 0);

  int width() const { return width_; }
  int height() const { return height_; }
  int requested_depth() const { return requested_depth_; }
  // Depth actually built: the deepest level that holds a non-empty patch.
  int depth() const { return depth_; }
  std::size_t size() const { return patches_.size(); }

  const ScreenPatch& patch(std::size_t i) const { return patches_[i]; }
  const std::vector<ScreenPatch>& patches() const { return patches_; }
  bool is_leaf(std::size_t i) const { return leaf_[i] != 0; }
  int level(std::size_t i) const;  // root = 0

  static constexpr std::size_t first_child(std::size_t i) { return 4 * i + 1; }
  static constexpr std::size_t parent(std::size_t i) { return (i - 1) / 4; }
  // The non-empty children of an inner patch (count 0 for a leaf), in index order.
  struct Children {
    std::array<std::uint32_t, 4> index{};
    int count = 0;
  };
  Children children(std::size_t i) const;

  // The leaf patches (non-empty), in index order; they partition the image.
  std::vector<std::uint32_t> leaves() const;

 private:
  int width_ = 0, height_ = 0;
  int requested_depth_ = 0, depth_ = 0;
  int min_patch_pixels_ = 0;
  std::vector<ScreenPatch> patches_;
  std::vector<std::uint8_t> leaf_;
};

}  // namespace oqbench::oq
