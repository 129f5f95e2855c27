#pragma once
// 2D textures with immutable storage (glTextureStorage2D), nearest filtering and clamp-to-edge by
// default: the passes of the OQ method read texels, they never filter them.
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gpu_memory.hpp"

#include <cstddef>
#include <cstdint>

namespace oqbench {

enum class TextureFormat {
  R8,
  RG8,
  RGBA8,
  R16F,
  RG16F,
  RGB16F,
  RGBA16F,
  R32F,
  RG32F,
  RGB32F,
  RGBA32F,
  R32UI,
  RG32UI,
  RGBA32UI,
  R32I,
  Depth24,
  Depth32F,
  Depth16,
  Depth24Stencil8,
};

// How a format is stored and how it travels to and from the CPU (upload / read-back).
struct TextureFormatInfo {
  const char* name;        // "RGBA32F"
  GLenum internal_format;  // GL_RGBA32F
  GLenum pixel_format;     // GL_RGBA, GL_RGBA_INTEGER, GL_DEPTH_COMPONENT, GL_DEPTH_STENCIL
  GLenum pixel_type;       // GL_FLOAT, GL_UNSIGNED_BYTE, GL_UNSIGNED_INT, GL_INT, ...
  int channels;            // components per texel on the CPU side
  std::size_t cpu_bytes;   // bytes per texel on the CPU side (pixel_format x pixel_type)
  bool depth;              // a depth (or depth-stencil) format: attach as depth
  bool integer;            // an integer format (read with usampler/isampler, clear with uint/int)
  std::size_t gpu_bytes;   // bytes per texel of the internal format (GPU memory accounting)
};
// CPU-side types: 8-bit formats -> std::uint8_t; 16F/32F and depth formats -> float (converted by
// GL); 32UI -> std::uint32_t; 32I -> std::int32_t; Depth24Stencil8 -> packed std::uint32_t.
const TextureFormatInfo& texture_format_info(TextureFormat format);

class GlTexture2D {
 public:
  GlTexture2D() = default;  // no GL object
  GlTexture2D(int width, int height, TextureFormat format, int levels = 1);
  // The same, with the name errors and KHR_debug give it ("ray origins").
  GlTexture2D(int width, int height, TextureFormat format, const char* label, int levels = 1);
  ~GlTexture2D();
  GlTexture2D(GlTexture2D&& other) noexcept;
  GlTexture2D& operator=(GlTexture2D&& other) noexcept;
  GlTexture2D(const GlTexture2D&) = delete;
  GlTexture2D& operator=(const GlTexture2D&) = delete;

  GLuint id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }
  TextureFormat format() const { return format_; }
  const TextureFormatInfo& format_info() const { return texture_format_info(format_); }
  // The bytes its storage needs (all levels), counted in the GpuPool current at construction.
  std::size_t bytes() const { return bytes_; }
  explicit operator bool() const { return id_ != 0; }

  // Whole level 0 from tightly packed CPU data in the format's CPU layout, rows bottom-up (GL order);
  // throws GlError when `bytes` is not width * height * cpu_bytes.
  void upload(const void* data, std::size_t bytes);
  // Sets every texel of level 0 to `value` (in the CPU layout: e.g. 4 floats for RGBA32F, one
  // uint32 for R32UI, one float for depth); nullptr clears to zero.
  void clear(const void* value = nullptr);

  void set_filter(GLenum min_filter, GLenum mag_filter);
  void bind_unit(GLuint unit) const;  // sampler binding (glBindTextureUnit)
  // Image load/store binding of level 0 (GL_READ_ONLY / GL_WRITE_ONLY / GL_READ_WRITE). Three-
  // channel formats (RGB16F, RGB32F) cannot be bound as images in GL: throws GlError for them.
  void bind_image(GLuint unit, GLenum access) const;

 private:
  void release();
  GLuint id_ = 0;
  int width_ = 0;
  int height_ = 0;
  TextureFormat format_ = TextureFormat::RGBA8;
  std::size_t bytes_ = 0;
  GpuPool pool_ = GpuPool::other;
};

}  // namespace oqbench
