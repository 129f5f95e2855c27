#pragma once
// A GL vertex array object that deletes itself (RAII, movable); created on construction.
#include "renderer/gl/gl.hpp"

namespace oqbench {

class GlVertexArray {
 public:
  GlVertexArray();
  ~GlVertexArray();
  GlVertexArray(GlVertexArray&& other) noexcept;
  GlVertexArray& operator=(GlVertexArray&& other) noexcept;
  GlVertexArray(const GlVertexArray&) = delete;
  GlVertexArray& operator=(const GlVertexArray&) = delete;

  GLuint id() const { return id_; }
  void bind() const { glBindVertexArray(id_); }

 private:
  GLuint id_ = 0;
};

}  // namespace oqbench
