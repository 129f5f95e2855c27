#include "renderer/gl/gl_vertex_array.hpp"

#include <utility>

namespace oqbench {

GlVertexArray::GlVertexArray() { glCreateVertexArrays(1, &id_); }

GlVertexArray::~GlVertexArray() {
  if (id_) glDeleteVertexArrays(1, &id_);
}

GlVertexArray::GlVertexArray(GlVertexArray&& other) noexcept : id_(std::exchange(other.id_, 0)) {}

GlVertexArray& GlVertexArray::operator=(GlVertexArray&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteVertexArrays(1, &id_);
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

}  // namespace oqbench
