#pragma once
// The shader programs of the pair passes, one query and one render program per variant:
// rays from the camera (primary) or from textures, closest hit or any hit. Compiled on first use.
#include "renderer/gl/gl_shader_program.hpp"

#include <map>
#include <utility>

namespace oq {

enum class RaySource { Camera, Textures };

struct PairProgramPair {
  GlShaderProgram query;
  GlShaderProgram render;
};

class PairPrograms {
 public:
  const PairProgramPair& get(RaySource source, bool any_hit);

 private:
  std::map<std::pair<int, int>, PairProgramPair> programs_;
};

}  // namespace oq
