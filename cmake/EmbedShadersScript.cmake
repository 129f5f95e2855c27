# cmake -DOUT_DIR=... -DFILES="a.glsl;b.glsl" -P EmbedShadersScript.cmake
set(entries "")
foreach(f IN LISTS FILES)
  get_filename_component(n ${f} NAME)
  file(READ ${f} body)
  # Raw string literal; the delimiter never occurs in GLSL.
  string(APPEND entries "    {\"${n}\", R\"oqglsl(${body})oqglsl\"},\n")
endforeach()
file(WRITE ${OUT_DIR}/oq_shaders.hpp.tmp
"#pragma once\n#include <string_view>\n#include <vector>\nnamespace oqbench {\n"
"// The source of an embedded shader (renderer/shaders/NAME); throws std::out_of_range if unknown.\n"
"std::string_view shader_source(std::string_view name);\n"
"std::vector<std::string_view> shader_names();\n}\n")
file(WRITE ${OUT_DIR}/oq_shaders.cpp.tmp
"#include \"oq_shaders.hpp\"\n#include <stdexcept>\n#include <string>\n#include <utility>\n"
"namespace oqbench {\nnamespace {\nconst std::pair<std::string_view, std::string_view> kShaders[] = {\n${entries}    {\"\", \"\"}};\n}\n"
"std::string_view shader_source(std::string_view name) {\n"
"  for (const auto& [n, s] : kShaders) if (!n.empty() && n == name) return s;\n"
"  throw std::out_of_range(\"no embedded shader named \" + std::string(name));\n}\n"
"std::vector<std::string_view> shader_names() {\n  std::vector<std::string_view> v;\n"
"  for (const auto& [n, s] : kShaders) if (!n.empty()) v.push_back(n);\n  return v;\n}\n}\n")
foreach(x oq_shaders.hpp oq_shaders.cpp)
  file(COPY_FILE ${OUT_DIR}/${x}.tmp ${OUT_DIR}/${x} ONLY_IF_DIFFERENT)
endforeach()
