#include "renderer/oq/passes/pair_programs.hpp"

#include "renderer/gl/shader_assembly.hpp"

#include <string>
#include <vector>

namespace oqbench::oq {

const PairProgramPair& PairPrograms::get(RaySource source, bool any_hit, bool gpu_counters) {
  const int key = int(source) * 4 + int(any_hit) * 2 + int(gpu_counters);
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;
  ShaderDefines defines;
  defines.set("RAY_SOURCE_CAMERA", source == RaySource::Camera ? 1LL : 0LL);
  defines.set("ANY_HIT", any_hit ? 1LL : 0LL);
  defines.set("GPU_COUNTERS", gpu_counters ? 1LL : 0LL);
  defines.set("QUERY_STRIDE", (long long)options_.query_stride);
  defines.set("ROBUST_NUMERICS", options_.robust_numerics ? 1LL : 0LL);
  const std::string variant =
      std::string(source == RaySource::Camera ? "camera" : "textures") + (any_hit ? "-any" : "-closest");
  // The shared GPU layout (bvh_node.glsl, pair_layout.glsl) first, then the ray tests and camera
  // rays the GL traversal kernels share, then what the passes share.
  const std::vector<const char*> common = {"bvh_node.glsl", "pair_layout.glsl", "ray_tests.glsl", "camera_ray.glsl",
                                           "pair_common.glsl"};
  const std::string query_src = assemble_shader(common, "pair_query.frag.glsl");
  const std::string render_src = assemble_shader(common, "pair_render.frag.glsl");
  const std::string vertex_src = assemble_shader({"pair_layout.glsl"}, "pair.vert.glsl");
  const ShaderStage vertex{GL_VERTEX_SHADER, "pair.vert.glsl", vertex_src};
  PairProgramPair p;
  p.query = GlShaderProgram::graphics("pair-query-" + variant, vertex,
                                      {GL_FRAGMENT_SHADER, "pair_query.frag.glsl", query_src}, defines);
  p.render = GlShaderProgram::graphics("pair-render-" + variant, vertex,
                                       {GL_FRAGMENT_SHADER, "pair_render.frag.glsl", render_src}, defines);
  return programs_.emplace(key, std::move(p)).first->second;
}

}  // namespace oqbench::oq
