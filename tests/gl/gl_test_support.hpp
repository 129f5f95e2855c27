#pragma once
// Helpers shared by the GL tests: contexts per backend and a tiny scene-free draw setup.
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gl_context.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

namespace oqbench::test {

// A context of `backend`, or nullopt with the failure message in `why` (backends other than osmesa
// may be absent on a machine).
inline std::unique_ptr<GlContext> try_context(const std::string& backend, std::string* why = nullptr,
                                              std::optional<bool> debug = std::nullopt) {
  try {
    return std::make_unique<GlContext>(GlContextOptions{backend, 0, debug});
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return nullptr;
  }
}

// The vertex shader every test pass uses: a full-viewport triangle from gl_VertexID, no buffers.
inline constexpr const char* kFullscreenVertex = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// An empty vertex array object (core profiles need one bound to draw).
class EmptyVertexArray {
 public:
  EmptyVertexArray() {
    glCreateVertexArrays(1, &id_);
    glBindVertexArray(id_);
  }
  ~EmptyVertexArray() { glDeleteVertexArrays(1, &id_); }
  EmptyVertexArray(const EmptyVertexArray&) = delete;
  EmptyVertexArray& operator=(const EmptyVertexArray&) = delete;
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace oqbench::test
