#pragma once
// The shader programs of the pair passes, one query and one render program per variant:
// rays from the camera (primary) or from textures, closest hit or any hit, with or without the
// GPU test counters. Compiled on first use.
#include "renderer/gl/gl_shader_program.hpp"

#include <map>

namespace oqbench::oq {

enum class RaySource { Camera, Textures };

struct PairProgramPair {
  GlShaderProgram query;
  GlShaderProgram render;
};

class PairPrograms {
 public:
  const PairProgramPair& get(RaySource source, bool any_hit, bool gpu_counters);

 private:
  std::map<int, PairProgramPair> programs_;
};

}  // namespace oqbench::oq
