#pragma once
// The passes of a rasterizing method's frame that a run's ray plan needs, by their FrameStats pass
// names (run.json's ray_plan.passes).
#include <string_view>

namespace oqbench {

enum class RenderPass { gbuffer, shading, ray_init, composite };
// "gbuffer", "shading", "ray_init", "composite".
std::string_view render_pass_name(RenderPass pass);

}  // namespace oqbench
