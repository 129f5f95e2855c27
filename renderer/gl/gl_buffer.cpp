#include "renderer/gl/gl_buffer.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gpu_memory.hpp"

#include <fmt/format.h>

#include <utility>

namespace oqbench {

GlBuffer::GlBuffer(std::size_t bytes, const void* data, GLenum usage) { allocate(bytes, data, usage); }

GlBuffer::~GlBuffer() { release(); }

GlBuffer::GlBuffer(GlBuffer&& other) noexcept
    : id_(std::exchange(other.id_, 0)),
      size_(std::exchange(other.size_, 0)),
      pool_(other.pool_),
      label_(std::move(other.label_)) {}

GlBuffer& GlBuffer::operator=(GlBuffer&& other) noexcept {
  if (this != &other) {
    release();
    id_ = std::exchange(other.id_, 0);
    size_ = std::exchange(other.size_, 0);
    pool_ = other.pool_;
    label_ = std::move(other.label_);
  }
  return *this;
}

void GlBuffer::release() {
  if (id_) {
    glDeleteBuffers(1, &id_);
    gpu_bytes_freed(pool_, size_);
  }
  id_ = 0;
  size_ = 0;
}

void GlBuffer::allocate(std::size_t bytes, const void* data, GLenum usage) {
  const bool resized = id_ != 0;
  if (resized)
    gpu_bytes_freed(pool_, size_);
  else
    glCreateBuffers(1, &id_);
  if (!resized && !label_.empty()) glObjectLabel(GL_BUFFER, id_, GLsizei(label_.size()), label_.data());
  {
    // A zero-sized store is legal but cannot be bound with glBindBufferRange; keep one byte.
    const GlAllocationScope scope;
    glNamedBufferData(id_, static_cast<GLsizeiptr>(bytes == 0 ? 1 : bytes), bytes ? data : nullptr, usage);
  }
  size_ = 0;
  gl_check_allocation(fmt::format("the buffer '{}'", label_.empty() ? "unnamed" : label_), bytes);
  size_ = bytes;
  // A new buffer counts in the current pool; a resized one stays in its own (its owner's).
  if (resized) {
    const GpuPoolScope own(pool_);
    gpu_bytes_allocated(bytes);
  } else {
    pool_ = gpu_bytes_allocated(bytes);
  }
}

void GlBuffer::set_label(std::string label) {
  label_ = std::move(label);
  if (id_ && !label_.empty()) glObjectLabel(GL_BUFFER, id_, GLsizei(label_.size()), label_.data());
}

bool GlBuffer::reserve(std::size_t bytes, GLenum usage) {
  if (id_ && bytes <= size_) return false;
  allocate(bytes, nullptr, usage);
  return true;
}

void GlBuffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
  if (offset + bytes > size_)
    throw GlError(fmt::format("GlBuffer::upload of {} bytes at {} exceeds its {} bytes", bytes, offset, size_));
  if (bytes) glNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void GlBuffer::download(void* data, std::size_t bytes, std::size_t offset) const {
  if (offset + bytes > size_)
    throw GlError(fmt::format("GlBuffer::download of {} bytes at {} exceeds its {} bytes", bytes, offset, size_));
  if (bytes) glGetNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void GlBuffer::clear_to_zero() {
  if (!id_) return;
  glClearNamedBufferData(id_, GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, nullptr);
}

void GlBuffer::bind(GLenum target) const { glBindBuffer(target, id_); }

void GlBuffer::bind_base(GLenum target, GLuint index) const { glBindBufferBase(target, index, id_); }

void GlBuffer::bind_range(GLenum target, GLuint index, std::size_t offset, std::size_t bytes) const {
  if (offset + bytes > size_)
    throw GlError(fmt::format("GlBuffer::bind_range {}+{} exceeds its {} bytes", offset, bytes, size_));
  glBindBufferRange(target, index, id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes));
}

}  // namespace oqbench
