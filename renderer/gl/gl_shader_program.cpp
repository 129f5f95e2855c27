#include "renderer/gl/gl_shader_program.hpp"

#include "renderer/gl/gl_error.hpp"

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <utility>

namespace oqbench {
namespace {

// Info logs are multi-line; errors are reported on one line.
std::string one_line(std::string log) {
  while (!log.empty() && (log.back() == '\n' || log.back() == ' ' || log.back() == '\0')) log.pop_back();
  std::string out;
  for (char c : log) {
    if (c == '\n') {
      out += " | ";
    } else if (c != '\r') {
      out += c;
    }
  }
  return out.empty() ? "(empty log)" : out;
}

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log;
}

std::string program_log(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  glGetProgramInfoLog(program, length, nullptr, log.data());
  return log;
}

const char* stage_name(GLenum type) {
  switch (type) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_TESS_CONTROL_SHADER: return "tessellation control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation evaluation";
    case GL_COMPUTE_SHADER: return "compute";
    default: return "unknown-stage";
  }
}

}  // namespace

ShaderDefines& ShaderDefines::set(std::string name, std::string value) {
  for (auto& [n, v] : defines_) {
    if (n == name) {
      v = std::move(value);
      return *this;
    }
  }
  defines_.emplace_back(std::move(name), std::move(value));
  return *this;
}

ShaderDefines& ShaderDefines::set(std::string name, long long value) {
  return set(std::move(name), std::to_string(value));
}

ShaderDefines& ShaderDefines::set(std::string name, double value) {
  if (!std::isfinite(value)) throw GlError(fmt::format("shader define {} = {} is not a finite number", name, value));
  std::string text = fmt::format("{:.9g}", value);
  // GLSL needs a float literal: "2" would be an int.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return set(std::move(name), std::move(text));
}

std::string ShaderDefines::text() const {
  std::string out;
  for (const auto& [name, value] : defines_) out += fmt::format("#define {} {}\n", name, value);
  return out;
}

std::string inject_prelude(std::string_view name, std::string_view source, std::string_view prelude) {
  std::size_t line_start = 0;
  int line_number = 1;
  while (line_start < source.size()) {
    std::size_t line_end = source.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = source.size();
    const std::string_view line = source.substr(line_start, line_end - line_start);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && line.substr(first).starts_with("#version")) {
      const std::size_t after = std::min(line_end + 1, source.size());
      std::string out(source.substr(0, after));
      if (line_end == source.size()) out += '\n';
      out += prelude;
      if (!prelude.empty() && prelude.back() != '\n') out += '\n';
      // GLSL 3.30+: the line after "#line N" is line N, so the log keeps the file's numbering.
      out += fmt::format("#line {}\n", line_number + 1);
      out += source.substr(after);
      return out;
    }
    line_start = line_end + 1;
    ++line_number;
  }
  throw GlError(fmt::format("shader '{}' has no #version line", name));
}

GlShaderProgram::GlShaderProgram(std::string name, const std::vector<ShaderStage>& stages, const ShaderDefines& defines)
    : name_(std::move(name)) {
  if (stages.empty()) throw GlError(fmt::format("program '{}' has no shader stages", name_));
  const std::string prelude = defines.text();
  std::vector<GLuint> shaders;
  auto delete_shaders = [&] {
    for (GLuint s : shaders) glDeleteShader(s);
  };
  std::string stage_list;
  bool has_compute = false;
  for (const ShaderStage& stage : stages) {
    const std::string text = inject_prelude(stage.name, stage.source, prelude);
    const GLuint shader = glCreateShader(stage.type);
    shaders.push_back(shader);
    const char* ptr = text.c_str();
    const GLint length = static_cast<GLint>(text.size());
    glShaderSource(shader, 1, &ptr, &length);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      const std::string log = one_line(shader_log(shader));
      delete_shaders();
      throw GlError(fmt::format("{} shader '{}' of program '{}' failed to compile: {}", stage_name(stage.type),
                                stage.name, name_, log));
    }
    stage_list += (stage_list.empty() ? "" : ", ") + stage.name;
    has_compute = has_compute || stage.type == GL_COMPUTE_SHADER;
  }
  id_ = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(id_, s);
  glLinkProgram(id_);
  for (GLuint s : shaders) glDetachShader(id_, s);
  delete_shaders();
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = one_line(program_log(id_));
    release();
    throw GlError(fmt::format("program '{}' ({}) failed to link: {}", name_, stage_list, log));
  }
  if (has_compute) {
    GLint size[3] = {1, 1, 1};
    glGetProgramiv(id_, GL_COMPUTE_WORK_GROUP_SIZE, size);
    local_size_ =
        glm::uvec3(static_cast<unsigned>(size[0]), static_cast<unsigned>(size[1]), static_cast<unsigned>(size[2]));
  }
}

GlShaderProgram GlShaderProgram::graphics(std::string name, const ShaderStage& vertex, const ShaderStage& fragment,
                                          const ShaderDefines& defines) {
  return GlShaderProgram(std::move(name), {vertex, fragment}, defines);
}

GlShaderProgram GlShaderProgram::compute(std::string name, const ShaderStage& compute_stage,
                                         const ShaderDefines& defines) {
  return GlShaderProgram(std::move(name), {compute_stage}, defines);
}

GlShaderProgram::~GlShaderProgram() { release(); }

GlShaderProgram::GlShaderProgram(GlShaderProgram&& other) noexcept
    : id_(std::exchange(other.id_, 0)),
      name_(std::move(other.name_)),
      local_size_(other.local_size_),
      locations_(std::move(other.locations_)) {}

GlShaderProgram& GlShaderProgram::operator=(GlShaderProgram&& other) noexcept {
  if (this != &other) {
    release();
    id_ = std::exchange(other.id_, 0);
    name_ = std::move(other.name_);
    local_size_ = other.local_size_;
    locations_ = std::move(other.locations_);
  }
  return *this;
}

void GlShaderProgram::release() {
  if (id_) glDeleteProgram(id_);
  id_ = 0;
  locations_.clear();
}

void GlShaderProgram::use() const { glUseProgram(id_); }

void GlShaderProgram::dispatch_covering(unsigned x, unsigned y, unsigned z) const {
  auto groups = [](unsigned n, unsigned size) { return (n + size - 1) / size; };
  glUseProgram(id_);
  glDispatchCompute(groups(x, local_size_.x), groups(y, local_size_.y), groups(z, local_size_.z));
}

GLint GlShaderProgram::uniform_location(std::string_view uniform) const {
  std::string key(uniform);
  if (auto it = locations_.find(key); it != locations_.end()) return it->second;
  const GLint location = glGetUniformLocation(id_, key.c_str());
  locations_.emplace(std::move(key), location);
  return location;
}

void GlShaderProgram::set(std::string_view u, int v) const { glProgramUniform1i(id_, uniform_location(u), v); }
void GlShaderProgram::set(std::string_view u, unsigned v) const { glProgramUniform1ui(id_, uniform_location(u), v); }
void GlShaderProgram::set(std::string_view u, bool v) const { glProgramUniform1i(id_, uniform_location(u), v ? 1 : 0); }
void GlShaderProgram::set(std::string_view u, float v) const { glProgramUniform1f(id_, uniform_location(u), v); }
void GlShaderProgram::set(std::string_view u, const glm::vec2& v) const {
  glProgramUniform2fv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::vec3& v) const {
  glProgramUniform3fv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::vec4& v) const {
  glProgramUniform4fv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::ivec2& v) const {
  glProgramUniform2iv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::ivec4& v) const {
  glProgramUniform4iv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::uvec2& v) const {
  glProgramUniform2uiv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::uvec4& v) const {
  glProgramUniform4uiv(id_, uniform_location(u), 1, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::mat3& v) const {
  glProgramUniformMatrix3fv(id_, uniform_location(u), 1, GL_FALSE, glm::value_ptr(v));
}
void GlShaderProgram::set(std::string_view u, const glm::mat4& v) const {
  glProgramUniformMatrix4fv(id_, uniform_location(u), 1, GL_FALSE, glm::value_ptr(v));
}

}  // namespace oqbench
