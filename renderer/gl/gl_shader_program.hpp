#pragma once
// Shader programs built from embedded GLSL sources (e.g. oqbench::shader_source("pair_query.frag.glsl")
// or inline strings). A `#define` prelude is inserted right after each source's #version line, with
// a #line directive so the compile log's line numbers still match the original source. Compile and
// link failures throw GlError naming the program, the shader and the (one-lined) info log.
#include "renderer/gl/gl.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace oqbench {

// "#define NAME VALUE" lines for the prelude.
class ShaderDefines {
 public:
  ShaderDefines& set(std::string name, std::string value = "1");
  ShaderDefines& set(std::string name, long long value);
  ShaderDefines& set(std::string name, double value);  // a float literal that round-trips a float
  std::string text() const;                            // the #define lines, '\n'-terminated
  bool empty() const { return defines_.empty(); }

 private:
  std::vector<std::pair<std::string, std::string>> defines_;
};

struct ShaderStage {
  GLenum type;              // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER, ...
  std::string name;         // for messages: usually the file name, "pair_query.frag.glsl"
  std::string_view source;  // must start with (comments/blank lines and) a #version line
};

// Inserts `prelude` after the #version line of `source` (throws GlError naming `name` if there is
// none). Exposed for tests.
std::string inject_prelude(std::string_view name, std::string_view source, std::string_view prelude);

class GlShaderProgram {
 public:
  GlShaderProgram() = default;  // no GL object
  GlShaderProgram(std::string name, const std::vector<ShaderStage>& stages, const ShaderDefines& defines = {});
  // Shorthands for the two shapes the passes use.
  static GlShaderProgram graphics(std::string name, const ShaderStage& vertex, const ShaderStage& fragment,
                                  const ShaderDefines& defines = {});
  static GlShaderProgram compute(std::string name, const ShaderStage& compute_stage, const ShaderDefines& defines = {});
  ~GlShaderProgram();
  GlShaderProgram(GlShaderProgram&& other) noexcept;
  GlShaderProgram& operator=(GlShaderProgram&& other) noexcept;
  GlShaderProgram(const GlShaderProgram&) = delete;
  GlShaderProgram& operator=(const GlShaderProgram&) = delete;

  GLuint id() const { return id_; }
  const std::string& name() const { return name_; }
  explicit operator bool() const { return id_ != 0; }

  void use() const;  // glUseProgram
  // Compute programs: glDispatchCompute with enough groups of the shader's local size to cover
  // (x, y, z) invocations.
  void dispatch_covering(unsigned x, unsigned y = 1, unsigned z = 1) const;

  // Uniform location by name, cached; -1 when the program has no such active uniform.
  GLint uniform_location(std::string_view uniform) const;
  bool has_uniform(std::string_view uniform) const { return uniform_location(uniform) >= 0; }

  // Uniform setters (glProgramUniform*: no need to use() first). As in GL, setting a uniform the
  // compiler removed (location -1) is silently ignored, so that a driver that optimises more
  // aggressively does not turn into an error.
  void set(std::string_view uniform, int v) const;
  void set(std::string_view uniform, unsigned v) const;
  void set(std::string_view uniform, bool v) const;
  void set(std::string_view uniform, float v) const;
  void set(std::string_view uniform, const glm::vec2& v) const;
  void set(std::string_view uniform, const glm::vec3& v) const;
  void set(std::string_view uniform, const glm::vec4& v) const;
  void set(std::string_view uniform, const glm::ivec2& v) const;
  void set(std::string_view uniform, const glm::ivec4& v) const;
  void set(std::string_view uniform, const glm::uvec2& v) const;
  void set(std::string_view uniform, const glm::uvec4& v) const;
  void set(std::string_view uniform, const glm::mat3& v) const;
  void set(std::string_view uniform, const glm::mat4& v) const;

 private:
  void release();
  GLuint id_ = 0;
  std::string name_;
  glm::uvec3 local_size_{1, 1, 1};
  mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace oqbench
