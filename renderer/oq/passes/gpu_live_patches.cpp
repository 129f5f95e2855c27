#include "renderer/oq/passes/gpu_live_patches.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/shader_assembly.hpp"
#include "renderer/oq/passes/pair_layout.hpp"

#include <glm/glm.hpp>

namespace oqbench::oq {

GpuLivePatches::GpuLivePatches(const ScreenPatchHierarchy& sph) : sph_(sph) {
  program_ = GlShaderProgram::compute(
      "oq-live-patches",
      {GL_COMPUTE_SHADER, "live_patches.comp.glsl", assemble_shader({"pair_layout.glsl"}, "live_patches.comp.glsl")});
  std::vector<glm::ivec4> rects(sph.size());
  std::vector<std::uint32_t> leaf(sph.size());
  for (std::size_t i = 0; i < sph.size(); ++i) {
    const ScreenPatch& p = sph.patch(i);
    rects[i] = glm::ivec4(p.x0, p.y0, p.x1, p.y1);
    leaf[i] = sph.is_leaf(i) ? 1u : 0u;
  }
  patches_.set_label("live patches");
  patches_.allocate(rects.size() * sizeof(glm::ivec4), rects.data(), GL_STATIC_DRAW);
  leaf_flags_.set_label("patch leaf flags");
  leaf_flags_.allocate(leaf.size() * sizeof(std::uint32_t), leaf.data(), GL_STATIC_DRAW);
  live_.set_label("live patch flags");
  live_.allocate(sph.size() * sizeof(std::uint32_t), nullptr, GL_DYNAMIC_READ);
  program_.set("u_size", glm::ivec2(sph.width(), sph.height()));
  gl_check("creating the live patch pass");
}

std::vector<std::uint8_t> GpuLivePatches::mask(const GlTexture2D& origin, const GlTexture2D& direction) {
  live_.clear_to_zero();
  program_.use();
  origin.bind_unit(pair_layout::RAY_ORG_UNIT);
  direction.bind_unit(pair_layout::RAY_DIR_UNIT);
  patches_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::PATCH_RECT_BINDING);
  leaf_flags_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::PATCH_LEAF_BINDING);
  live_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::LIVE_PATCH_BINDING);
  program_.dispatch_covering(unsigned(sph_.width()), unsigned(sph_.height()));
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  readback_.resize(sph_.size());
  live_.download(readback_.data(), readback_.size() * sizeof(std::uint32_t));
  std::vector<std::uint8_t> live(sph_.size());
  for (std::size_t i = 0; i < live.size(); ++i) live[i] = readback_[i] != 0 ? 1 : 0;
  propagate_live_leaves(sph_, live);
  gl_check("finding the live patches");
  return live;
}

}  // namespace oqbench::oq
