#include "renderer/plan/render_pass.hpp"

namespace oqbench {

std::string_view render_pass_name(RenderPass pass) {
  switch (pass) {
    case RenderPass::gbuffer: return "gbuffer";
    case RenderPass::shading: return "shading";
    case RenderPass::ray_init: return "ray_init";
    case RenderPass::composite: return "composite";
  }
  return "?";
}

}  // namespace oqbench
