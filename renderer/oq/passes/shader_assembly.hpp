#pragma once
// The OQ method's shader sources as GL compiles them: "#version 450 core", the named shared files
// (embedded renderer/shaders/*.glsl) and the stage's own file, whose lines keep their numbers in
// compiler messages ("#line 1"). GLSL has no #include; this is the one place that stands in for it.
#include <string>
#include <vector>

namespace oqbench::oq {

std::string assemble_shader(const std::vector<const char*>& parts, const char* body);

}  // namespace oqbench::oq
