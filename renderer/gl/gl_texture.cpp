#include "renderer/gl/gl_texture.hpp"

#include "renderer/gl/gl_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

namespace oqbench {

const TextureFormatInfo& texture_format_info(TextureFormat format) {
  static const TextureFormatInfo table[] = {
      {"R8", GL_R8, GL_RED, GL_UNSIGNED_BYTE, 1, 1, false, false, 1},
      {"RG8", GL_RG8, GL_RG, GL_UNSIGNED_BYTE, 2, 2, false, false, 2},
      {"RGBA8", GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, 4, 4, false, false, 4},
      {"R16F", GL_R16F, GL_RED, GL_FLOAT, 1, 4, false, false, 2},
      {"RG16F", GL_RG16F, GL_RG, GL_FLOAT, 2, 8, false, false, 4},
      {"RGB16F", GL_RGB16F, GL_RGB, GL_FLOAT, 3, 12, false, false, 6},
      {"RGBA16F", GL_RGBA16F, GL_RGBA, GL_FLOAT, 4, 16, false, false, 8},
      {"R32F", GL_R32F, GL_RED, GL_FLOAT, 1, 4, false, false, 4},
      {"RG32F", GL_RG32F, GL_RG, GL_FLOAT, 2, 8, false, false, 8},
      {"RGB32F", GL_RGB32F, GL_RGB, GL_FLOAT, 3, 12, false, false, 12},
      {"RGBA32F", GL_RGBA32F, GL_RGBA, GL_FLOAT, 4, 16, false, false, 16},
      {"R32UI", GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, 1, 4, false, true, 4},
      {"RG32UI", GL_RG32UI, GL_RG_INTEGER, GL_UNSIGNED_INT, 2, 8, false, true, 8},
      {"RGBA32UI", GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT, 4, 16, false, true, 16},
      {"R32I", GL_R32I, GL_RED_INTEGER, GL_INT, 1, 4, false, true, 4},
      {"Depth24", GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_FLOAT, 1, 4, true, false, 4},
      {"Depth32F", GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, GL_FLOAT, 1, 4, true, false, 4},
      {"Depth16", GL_DEPTH_COMPONENT16, GL_DEPTH_COMPONENT, GL_FLOAT, 1, 4, true, false, 2},
      {"Depth24Stencil8", GL_DEPTH24_STENCIL8, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, 1, 4, true, false, 4},
  };
  static_assert(std::size(table) == static_cast<std::size_t>(TextureFormat::Depth24Stencil8) + 1);
  return table[static_cast<std::size_t>(format)];
}

GlTexture2D::GlTexture2D(int width, int height, TextureFormat format, int levels)
    : GlTexture2D(width, height, format, nullptr, levels) {}

GlTexture2D::GlTexture2D(int width, int height, TextureFormat format, const char* label, int levels)
    : width_(width), height_(height), format_(format) {
  const std::string name =
      fmt::format("the {}x{} {} texture '{}'", width, height, format_info().name, label ? label : "unnamed");
  if (width <= 0 || height <= 0 || levels <= 0)
    throw GlError(fmt::format("GlTexture2D: invalid size {}x{} ({} levels) of {}", width, height, levels, name));
  glCreateTextures(GL_TEXTURE_2D, 1, &id_);
  if (label) glObjectLabel(GL_TEXTURE, id_, -1, label);
  std::size_t bytes = 0;
  for (int l = 0, w = width, h = height; l < levels; ++l, w = std::max(1, w / 2), h = std::max(1, h / 2))
    bytes += std::size_t(w) * std::size_t(h) * format_info().gpu_bytes;
  {
    const GlAllocationScope scope;
    glTextureStorage2D(id_, levels, format_info().internal_format, width, height);
  }
  try {
    gl_check_allocation(name, bytes);
  } catch (...) {
    glDeleteTextures(1, &id_);
    id_ = 0;
    throw;
  }
  bytes_ = bytes;
  pool_ = gpu_bytes_allocated(bytes_);
  glTextureParameteri(id_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(id_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

GlTexture2D::~GlTexture2D() { release(); }

GlTexture2D::GlTexture2D(GlTexture2D&& other) noexcept
    : id_(std::exchange(other.id_, 0)),
      width_(std::exchange(other.width_, 0)),
      height_(std::exchange(other.height_, 0)),
      format_(other.format_),
      bytes_(std::exchange(other.bytes_, 0)),
      pool_(other.pool_) {}

GlTexture2D& GlTexture2D::operator=(GlTexture2D&& other) noexcept {
  if (this != &other) {
    release();
    id_ = std::exchange(other.id_, 0);
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    format_ = other.format_;
    bytes_ = std::exchange(other.bytes_, 0);
    pool_ = other.pool_;
  }
  return *this;
}

void GlTexture2D::release() {
  if (id_) {
    glDeleteTextures(1, &id_);
    gpu_bytes_freed(pool_, bytes_);
  }
  id_ = 0;
  bytes_ = 0;
}

void GlTexture2D::upload(const void* data, std::size_t bytes) {
  const TextureFormatInfo& f = format_info();
  const std::size_t expected = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * f.cpu_bytes;
  if (bytes != expected)
    throw GlError(fmt::format("GlTexture2D::upload: {} bytes for a {}x{} {} texture ({} expected)", bytes, width_,
                              height_, f.name, expected));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(id_, 0, 0, 0, width_, height_, f.pixel_format, f.pixel_type, data);
}

void GlTexture2D::clear(const void* value) {
  const TextureFormatInfo& f = format_info();
  glClearTexImage(id_, 0, f.pixel_format, f.pixel_type, value);
}

void GlTexture2D::set_filter(GLenum min_filter, GLenum mag_filter) {
  glTextureParameteri(id_, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(min_filter));
  glTextureParameteri(id_, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(mag_filter));
}

void GlTexture2D::bind_unit(GLuint unit) const { glBindTextureUnit(unit, id_); }

void GlTexture2D::bind_image(GLuint unit, GLenum access) const {
  const TextureFormatInfo& f = format_info();
  if (f.channels == 3 || f.depth)
    throw GlError(
        fmt::format("a {} texture cannot be bound as an image (use a 1-, 2- or 4-channel "
                    "colour format)",
                    f.name));
  glBindImageTexture(unit, id_, 0, GL_FALSE, 0, access, f.internal_format);
}

}  // namespace oqbench
