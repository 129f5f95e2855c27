#pragma once
// The shader programs of the pair passes, one query and one render program per variant:
// rays from the camera (primary) or from textures, closest hit or any hit, with or without the
// GPU test counters. Compiled on first use. The numerics options hold for every variant.
#include "renderer/gl/gl_shader_program.hpp"

#include <map>

namespace oqbench::oq {

enum class RaySource { Camera, Textures };

struct PairProgramPair {
  GlShaderProgram query;
  GlShaderProgram render;
};

// Approximations of the pair passes (OqParams; the defaults are exact).
struct PairShaderOptions {
  int query_stride = 1;         // query passes test every k-th ray in x and y (QUERY_STRIDE)
  bool robust_numerics = true;  // false: plain float slab and triangle tests (ROBUST_NUMERICS 0)
};

class PairPrograms {
 public:
  explicit PairPrograms(const PairShaderOptions& options = {}) : options_(options) {}
  const PairProgramPair& get(RaySource source, bool any_hit, bool gpu_counters);

 private:
  PairShaderOptions options_;
  std::map<int, PairProgramPair> programs_;
};

}  // namespace oqbench::oq
