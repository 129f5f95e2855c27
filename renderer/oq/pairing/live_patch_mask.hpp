#pragma once
// Which screen patches hold at least one live (castable) ray: the pairing never queries nor
// renders a pair whose patch holds none (Pairing::set_live_patches). By SPH index, nonzero = live;
// an empty mask means "every patch is live". Rays known on the CPU get theirs from the
// summed-area table of the active rays (O(1) per patch); rays built on the GPU (the frame path)
// from GpuLivePatches (renderer/oq/passes/gpu_live_patches.hpp), which marks the leaves and
// leaves their ancestors to propagate_live_leaves.
#include "renderer/oq/pairing/active_pixel_table.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace oqbench::oq {

// Empty when every pixel is active (the table says so), else one entry per SPH index.
std::vector<std::uint8_t> live_patch_mask(const ScreenPatchHierarchy& sph, const ActivePixelTable& active);

// `live` flags set at leaves only (sph.size() entries): marks every ancestor of a live leaf.
void propagate_live_leaves(const ScreenPatchHierarchy& sph, std::vector<std::uint8_t>& live);

// Number of live patches in a mask (all of the SPH's non-empty patches for an empty mask).
std::size_t live_patch_count(const ScreenPatchHierarchy& sph, const std::vector<std::uint8_t>& live);

}  // namespace oqbench::oq
