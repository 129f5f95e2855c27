#pragma once
// The live-patch mask (renderer/oq/pairing/live_patch_mask.hpp) of rays built on the GPU (the frame
// path): a compute pass (live_patches.comp.glsl) marks, per live pixel, the SPH leaf holding it;
// the leaf flags are read back and their ancestors marked on the CPU (propagate_live_leaves).
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/oq/pairing/live_patch_mask.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <cstdint>
#include <vector>

namespace oqbench::oq {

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
