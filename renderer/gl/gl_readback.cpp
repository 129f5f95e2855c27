#include "renderer/gl/gl_readback.hpp"

#include "renderer/gl/gl_error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace oqbench {

std::vector<std::uint8_t> read_texture_bytes(const GlTexture2D& texture, RowOrder order) {
  return read_texture_bytes(texture, texture.width(), texture.height(), order);
}

std::vector<std::uint8_t> read_texture_bytes(const GlTexture2D& texture, int width, int height, RowOrder order) {
  if (width < 0 || height < 0 || width > texture.width() || height > texture.height())
    throw GlError(fmt::format("read_texture: region {}x{} outside the {}x{} texture", width, height, texture.width(),
                              texture.height()));
  const TextureFormatInfo& f = texture.format_info();
  const std::size_t row = static_cast<std::size_t>(width) * f.cpu_bytes;
  const std::size_t rows = static_cast<std::size_t>(height);
  std::vector<std::uint8_t> bytes(row * rows);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  // Reading into client memory: no pixel pack buffer may be bound.
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glGetTextureSubImage(texture.id(), 0, 0, 0, 0, width, height, 1, f.pixel_format, f.pixel_type,
                       static_cast<GLsizei>(bytes.size()), bytes.data());
  if (order == RowOrder::top_down) {
    for (std::size_t y = 0; y < rows / 2; ++y)
      std::swap_ranges(bytes.begin() + static_cast<std::ptrdiff_t>(y * row),
                       bytes.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                       bytes.begin() + static_cast<std::ptrdiff_t>((rows - 1 - y) * row));
  }
  return bytes;
}

void check_readback_type(const GlTexture2D& texture, std::size_t component_bytes, bool is_float, bool is_signed) {
  const TextureFormatInfo& f = texture.format_info();
  const std::size_t expected_bytes = f.cpu_bytes / static_cast<std::size_t>(f.channels);
  const bool expected_float = f.pixel_type == GL_FLOAT;
  const bool expected_signed = expected_float || f.pixel_type == GL_INT;
  if (component_bytes != expected_bytes || is_float != expected_float || is_signed != expected_signed)
    throw GlError(fmt::format("read_texture: a {} texture reads back as {}-byte {} components", f.name, expected_bytes,
                              expected_float ? "float" : (expected_signed ? "signed" : "unsigned")));
}

const GlTexture2D& attached_color_texture(const GlFramebuffer& framebuffer, int index) {
  const GlTexture2D* t = framebuffer.color_texture(index);
  if (!t) throw GlError(fmt::format("framebuffer '{}' has no colour attachment {}", framebuffer.name(), index));
  return *t;
}

const GlTexture2D& attached_depth_texture(const GlFramebuffer& framebuffer) {
  const GlTexture2D* t = framebuffer.depth_texture();
  if (!t) throw GlError(fmt::format("framebuffer '{}' has no depth attachment", framebuffer.name()));
  return *t;
}

}  // namespace oqbench
