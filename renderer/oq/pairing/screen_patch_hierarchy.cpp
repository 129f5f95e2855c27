#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <stdexcept>
#include <string>

namespace oqbench::oq {

namespace {
// Whether a non-empty patch at `level` is split further.
bool splits(const ScreenPatch& p, int level, int max_depth, int min_patch_pixels) {
  if (level >= max_depth) return false;
  if (p.pixels() <= 1) return false;
  if (min_patch_pixels > 0 && p.pixels() < 4 * std::int64_t(min_patch_pixels)) return false;
  return true;
}

ScreenPatch quarter(const ScreenPatch& p, int k) {
  const int xm = p.x0 + (p.width() + 1) / 2;
  const int ym = p.y0 + (p.height() + 1) / 2;
  ScreenPatch c;
  c.x0 = (k & 1) ? xm : p.x0;
  c.x1 = (k & 1) ? p.x1 : xm;
  c.y0 = (k & 2) ? ym : p.y0;
  c.y1 = (k & 2) ? p.y1 : ym;
  return c;
}
}  // namespace

ScreenPatchHierarchy::ScreenPatchHierarchy(int width, int height, int max_depth, int min_patch_pixels)
    : width_(width), height_(height), requested_depth_(max_depth), min_patch_pixels_(min_patch_pixels) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("screen patch hierarchy: resolution " + std::to_string(width) + "x" +
                                std::to_string(height) + " is empty");
  if (max_depth < 0 || max_depth > kMaxDepth)
    throw std::invalid_argument("screen patch hierarchy: depth " + std::to_string(max_depth) + " is outside [0, " +
                                std::to_string(kMaxDepth) + "]");
  if (min_patch_pixels < 0) throw std::invalid_argument("screen patch hierarchy: min_patch_pixels < 0");

  // Level by level until no patch splits; the array is complete up to the last level built.
  patches_.push_back(ScreenPatch{0, 0, width, height});
  leaf_.push_back(0);
  std::size_t level_begin = 0, level_size = 1;
  for (int level = 0;; ++level) {
    bool any_split = false;
    for (std::size_t i = level_begin; i < level_begin + level_size; ++i) {
      const bool s = !patches_[i].empty() && splits(patches_[i], level, max_depth, min_patch_pixels);
      leaf_[i] = s ? 0 : 1;
      any_split = any_split || s;
    }
    if (!any_split) {
      depth_ = level;
      break;
    }
    // Children of every patch of this level (empty ones for leaves keep the array complete).
    const std::size_t next_begin = level_begin + level_size;
    patches_.resize(next_begin + 4 * level_size);
    leaf_.resize(patches_.size(), 1);
    for (std::size_t i = level_begin; i < level_begin + level_size; ++i)
      for (int k = 0; k < 4; ++k)
        patches_[first_child(i) + std::size_t(k)] = leaf_[i] ? ScreenPatch{} : quarter(patches_[i], k);
    level_begin = next_begin;
    level_size *= 4;
  }
}

int ScreenPatchHierarchy::level(std::size_t i) const {
  int l = 0;
  while (i > 0) {
    i = parent(i);
    ++l;
  }
  return l;
}

ScreenPatchHierarchy::Children ScreenPatchHierarchy::children(std::size_t i) const {
  Children c;
  if (is_leaf(i)) return c;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t ci = first_child(i) + k;
    if (!patches_[ci].empty()) c.index[std::size_t(c.count++)] = std::uint32_t(ci);
  }
  return c;
}

std::vector<std::uint32_t> ScreenPatchHierarchy::leaves() const {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < patches_.size(); ++i)
    if (leaf_[i] && !patches_[i].empty()) out.push_back(std::uint32_t(i));
  return out;
}

}  // namespace oqbench::oq
