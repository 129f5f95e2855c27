#pragma once
// Shader sources as GL compiles them (the OQ method's passes, the GL traversal kernels):
// "#version 450 core", the named shared files (the embedded *.glsl of renderer/shaders and
// reference/gl_kernels) and the stage's own file, whose lines keep their numbers in compiler
// messages ("#line 1"). GLSL has no #include; this is the one place that stands in for it.
#include <string>
#include <vector>

namespace oqbench {

std::string assemble_shader(const std::vector<const char*>& parts, const char* body);

}  // namespace oqbench
