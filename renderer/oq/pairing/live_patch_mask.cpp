#include "renderer/oq/pairing/live_patch_mask.hpp"

#include <stdexcept>

namespace oqbench::oq {

std::vector<std::uint8_t> live_patch_mask(const ScreenPatchHierarchy& sph, const ActivePixelTable& active) {
  if (active.all_active()) return {};
  std::vector<std::uint8_t> live(sph.size(), 0);
  for (std::size_t i = 0; i < sph.size(); ++i) live[i] = active.count(sph.patch(i)) > 0 ? 1 : 0;
  return live;
}

void propagate_live_leaves(const ScreenPatchHierarchy& sph, std::vector<std::uint8_t>& live) {
  if (live.size() != sph.size()) throw std::invalid_argument("propagate_live_leaves: wrong mask size");
  for (const std::uint32_t leaf : sph.leaves()) {
    if (!live[leaf]) continue;
    for (std::size_t i = leaf; i > 0;) {
      i = ScreenPatchHierarchy::parent(i);
      if (live[i]) break;  // the rest of the path is marked already
      live[i] = 1;
    }
  }
}

std::size_t live_patch_count(const ScreenPatchHierarchy& sph, const std::vector<std::uint8_t>& live) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < sph.size(); ++i) n += !sph.patch(i).empty() && (live.empty() || live[i] != 0);
  return n;
}

}  // namespace oqbench::oq
