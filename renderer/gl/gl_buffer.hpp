#pragma once
// A GL buffer object (SSBO, UBO, VBO, index or indirect buffer: the target is chosen at bind time).
// Move-only; the storage is mutable (glNamedBufferData), so allocate() may resize it. Its bytes
// count in the GpuPool current at its first allocate(), and stay there when it is resized
// (renderer/gl/gpu_memory.hpp).
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gpu_memory.hpp"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace oqbench {

class GlBuffer {
 public:
  GlBuffer() = default;  // no GL object until allocate()
  explicit GlBuffer(std::size_t bytes, const void* data = nullptr, GLenum usage = GL_DYNAMIC_DRAW);
  template <class T>
  static GlBuffer from(std::span<const T> data, GLenum usage = GL_STATIC_DRAW) {
    return GlBuffer(data.size_bytes(), data.data(), usage);
  }
  template <class T>
  static GlBuffer from(const std::vector<T>& data, GLenum usage = GL_STATIC_DRAW) {
    return from(std::span<const T>(data), usage);
  }
  ~GlBuffer();
  GlBuffer(GlBuffer&& other) noexcept;
  GlBuffer& operator=(GlBuffer&& other) noexcept;
  GlBuffer(const GlBuffer&) = delete;
  GlBuffer& operator=(const GlBuffer&) = delete;

  GLuint id() const { return id_; }
  std::size_t size() const { return size_; }
  // The name errors give it ("BVH nodes"); also the GL object's KHR_debug label once it exists.
  void set_label(std::string label);
  const std::string& label() const { return label_; }
  explicit operator bool() const { return id_ != 0; }

  // (Re)creates the storage with `bytes` bytes (contents undefined unless `data` is given).
  void allocate(std::size_t bytes, const void* data = nullptr, GLenum usage = GL_DYNAMIC_DRAW);
  // Grows the storage to at least `bytes` (contents lost on growth); returns true when it grew.
  bool reserve(std::size_t bytes, GLenum usage = GL_DYNAMIC_DRAW);

  // Copies into / out of the buffer at byte `offset`; throws GlError when out of range.
  void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
  template <class T>
  void upload(std::span<const T> data, std::size_t offset_bytes = 0) {
    upload(data.data(), data.size_bytes(), offset_bytes);
  }
  template <class T>
  void upload(const std::vector<T>& data, std::size_t offset_bytes = 0) {
    upload(std::span<const T>(data), offset_bytes);
  }
  void download(void* data, std::size_t bytes, std::size_t offset = 0) const;
  // The whole buffer (or `count` elements from element `first`) as T.
  template <class T>
  std::vector<T> download_as(std::size_t first = 0, std::size_t count = std::size_t(-1)) const {
    const std::size_t n = count == std::size_t(-1) ? size_ / sizeof(T) - first : count;
    std::vector<T> out(n);
    download(out.data(), n * sizeof(T), first * sizeof(T));
    return out;
  }
  // Fills the whole buffer with zero bytes (glClearNamedBufferData).
  void clear_to_zero();

  void bind(GLenum target) const;  // e.g. GL_ARRAY_BUFFER, GL_DRAW_INDIRECT_BUFFER
  // Indexed binding for GL_SHADER_STORAGE_BUFFER / GL_UNIFORM_BUFFER / GL_ATOMIC_COUNTER_BUFFER.
  void bind_base(GLenum target, GLuint index) const;
  void bind_range(GLenum target, GLuint index, std::size_t offset, std::size_t bytes) const;

 private:
  void release();
  GLuint id_ = 0;
  std::size_t size_ = 0;
  GpuPool pool_ = GpuPool::other;
  std::string label_;  // where its bytes are counted (gpu_memory.hpp)
};

}  // namespace oqbench
