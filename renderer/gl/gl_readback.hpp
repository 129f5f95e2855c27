#pragma once
// Copies textures and framebuffer attachments back to the CPU (tests, validation, image output).
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

namespace oqbench {

// GL stores row 0 at the bottom; RayImage, PinholeCamera and image files put y = 0 at the top.
enum class RowOrder { bottom_up, top_down };

// Level 0 as tightly packed bytes in the format's CPU layout (texture_format_info: channels x type);
// with `width` x `height`, only that region from the corner (0, 0) (e.g. a pool texture larger
// than the image it holds). Bottom-up rows are GL's order.
std::vector<std::uint8_t> read_texture_bytes(const GlTexture2D& texture, RowOrder order = RowOrder::bottom_up);
std::vector<std::uint8_t> read_texture_bytes(const GlTexture2D& texture, int width, int height,
                                             RowOrder order = RowOrder::bottom_up);

// Level 0 as width * height * channels values of T, which must match the format's CPU component
// type (float for 16F/32F/depth, std::uint8_t for 8-bit, std::uint32_t for UI, std::int32_t for I);
// throws GlError otherwise.
void check_readback_type(const GlTexture2D& texture, std::size_t component_bytes, bool is_float, bool is_signed);
template <class T>
std::vector<T> read_texture(const GlTexture2D& texture, int width, int height, RowOrder order = RowOrder::bottom_up) {
  static_assert(std::is_arithmetic_v<T>);
  check_readback_type(texture, sizeof(T), std::is_floating_point_v<T>, std::is_signed_v<T>);
  const std::vector<std::uint8_t> bytes = read_texture_bytes(texture, width, height, order);
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}
template <class T>
std::vector<T> read_texture(const GlTexture2D& texture, RowOrder order = RowOrder::bottom_up) {
  return read_texture<T>(texture, texture.width(), texture.height(), order);
}

// The texture at colour attachment `index` / the depth attachment of `framebuffer`, read as
// above; throw GlError when there is none.
const GlTexture2D& attached_color_texture(const GlFramebuffer& framebuffer, int index);
const GlTexture2D& attached_depth_texture(const GlFramebuffer& framebuffer);

template <class T>
std::vector<T> read_color_attachment(const GlFramebuffer& framebuffer, int index,
                                     RowOrder order = RowOrder::bottom_up) {
  return read_texture<T>(attached_color_texture(framebuffer, index), order);
}
template <class T>
std::vector<T> read_depth_attachment(const GlFramebuffer& framebuffer, RowOrder order = RowOrder::bottom_up) {
  return read_texture<T>(attached_depth_texture(framebuffer), order);
}

}  // namespace oqbench
