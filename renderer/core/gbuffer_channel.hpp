#pragma once
// The G-buffer channels a rasterizing method (a FrameRenderer) may fill, as a run's ray plan asks
// for them (renderer/plan/ray_plan.hpp), and their names in run.json.
#include <string_view>

namespace oqbench {

enum class GBufferChannel { depth, normal, diffuse, specular, shininess, mirror, transparency, ior };
// "depth", "normal", "diffuse", "specular", "shininess", "mirror", "transparency", "ior".
std::string_view gbuffer_channel_name(GBufferChannel channel);

}  // namespace oqbench
