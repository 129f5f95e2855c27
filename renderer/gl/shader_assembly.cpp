#include "renderer/gl/shader_assembly.hpp"

#include "oq_shaders.hpp"

namespace oqbench {

std::string assemble_shader(const std::vector<const char*>& parts, const char* body) {
  std::string s = "#version 450 core\n";
  for (const char* p : parts) {
    s += shader_source(p);
    s += "\n";
  }
  s += "#line 1\n";
  s += shader_source(body);
  return s;
}

}  // namespace oqbench
