#pragma once
// Which screen patches hold at least one live (castable) ray: the pairing never queries nor
// renders a pair whose patch holds none (Pairing::set_live_patches). By SPH index, nonzero = live;
// an empty mask means "every patch is live".
//  - rays known on the CPU: from the summed-area table of the active rays (O(1) per patch);
//  - rays built on the GPU (the frame path): GpuLivePatches marks, per live pixel, the SPH leaf
//    holding it (a compute pass), reads the leaf flags back and marks their ancestors.
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/oq/pairing/active_pixel_table.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <cstdint>
#include <vector>

namespace oqbench::oq {

// Empty when every pixel is active (the table says so), else one entry per SPH index.
std::vector<std::uint8_t> live_patch_mask(const ScreenPatchHierarchy& sph, const ActivePixelTable& active);

// `live` flags set at leaves only (sph.size() entries): marks every ancestor of a live leaf.
void propagate_live_leaves(const ScreenPatchHierarchy& sph, std::vector<std::uint8_t>& live);

// Number of live patches in a mask (all of the SPH's non-empty patches for an empty mask).
std::size_t live_patch_count(const ScreenPatchHierarchy& sph, const std::vector<std::uint8_t>& live);

class GpuLivePatches {
 public:
  explicit GpuLivePatches(const ScreenPatchHierarchy& sph);
  // The mask of the rays in `origin` / `direction` (texels of the SPH's resolution). Reads a small
  // buffer back: a sync with the passes that wrote the rays.
  std::vector<std::uint8_t> mask(const GlTexture2D& origin, const GlTexture2D& direction);

 private:
  const ScreenPatchHierarchy& sph_;
  GlShaderProgram program_;
  GlBuffer patches_, leaf_flags_, live_;
  std::vector<std::uint32_t> readback_;
};

}  // namespace oqbench::oq
