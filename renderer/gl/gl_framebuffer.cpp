#include "renderer/gl/gl_framebuffer.hpp"

#include "renderer/gl/gl_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace oqbench {

GlFramebuffer::GlFramebuffer(std::string name) : name_(std::move(name)) { glCreateFramebuffers(1, &id_); }

GlFramebuffer::~GlFramebuffer() { release(); }

GlFramebuffer::GlFramebuffer(GlFramebuffer&& other) noexcept
    : id_(std::exchange(other.id_, 0)),
      name_(std::move(other.name_)),
      width_(other.width_),
      height_(other.height_),
      colors_(std::move(other.colors_)),
      levels_(std::move(other.levels_)),
      depth_(std::exchange(other.depth_, nullptr)),
      depth_level_(other.depth_level_) {}

GlFramebuffer& GlFramebuffer::operator=(GlFramebuffer&& other) noexcept {
  if (this != &other) {
    release();
    id_ = std::exchange(other.id_, 0);
    name_ = std::move(other.name_);
    width_ = other.width_;
    height_ = other.height_;
    colors_ = std::move(other.colors_);
    levels_ = std::move(other.levels_);
    depth_ = std::exchange(other.depth_, nullptr);
    depth_level_ = other.depth_level_;
  }
  return *this;
}

void GlFramebuffer::release() {
  if (id_) glDeleteFramebuffers(1, &id_);
  id_ = 0;
}

void GlFramebuffer::adopt_size(const GlTexture2D& texture, int level) {
  const int w = std::max(1, texture.width() >> level);
  const int h = std::max(1, texture.height() >> level);
  bool first = depth_ == nullptr;
  for (const GlTexture2D* c : colors_) first = first && c == nullptr;
  if (!first && (w != width_ || h != height_))
    throw GlError(
        fmt::format("framebuffer '{}': attachment of {}x{} does not match its {}x{}", name_, w, h, width_, height_));
  width_ = w;
  height_ = h;
}

void GlFramebuffer::attach_color(int index, const GlTexture2D& texture, int level) {
  GLint max_attachments = 0;
  glGetIntegerv(GL_MAX_COLOR_ATTACHMENTS, &max_attachments);
  if (index < 0 || index >= max_attachments)
    throw GlError(
        fmt::format("framebuffer '{}': colour attachment {} out of range (0..{})", name_, index, max_attachments - 1));
  if (texture.format_info().depth)
    throw GlError(fmt::format("framebuffer '{}': {} texture attached as colour", name_, texture.format_info().name));
  if (static_cast<std::size_t>(index) < colors_.size()) colors_[static_cast<std::size_t>(index)] = nullptr;
  adopt_size(texture, level);
  glNamedFramebufferTexture(id_, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index), texture.id(), level);
  const auto slot = static_cast<std::size_t>(index);
  if (colors_.size() <= slot) {
    colors_.resize(slot + 1, nullptr);
    levels_.resize(slot + 1, 0);
  }
  colors_[slot] = &texture;
  levels_[slot] = level;
}

void GlFramebuffer::attach_depth(const GlTexture2D& texture, int level) {
  const TextureFormatInfo& f = texture.format_info();
  if (!f.depth) throw GlError(fmt::format("framebuffer '{}': {} texture attached as depth", name_, f.name));
  depth_ = nullptr;
  adopt_size(texture, level);
  const GLenum point = f.pixel_format == GL_DEPTH_STENCIL ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT;
  glNamedFramebufferTexture(id_, point, texture.id(), level);
  depth_ = &texture;
  depth_level_ = level;
}

void GlFramebuffer::detach_color(int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= colors_.size()) return;
  glNamedFramebufferTexture(id_, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index), 0, 0);
  colors_[static_cast<std::size_t>(index)] = nullptr;
}

void GlFramebuffer::check_complete() const {
  const GLenum status = glCheckNamedFramebufferStatus(id_, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    std::string formats;
    for (std::size_t i = 0; i < colors_.size(); ++i)
      if (colors_[i]) formats += fmt::format(" colour{}={}", i, colors_[i]->format_info().name);
    if (depth_) formats += fmt::format(" depth={}", depth_->format_info().name);
    throw GlError(fmt::format("framebuffer '{}' incomplete: {} (attachments:{})", name_, gl_enum_name(status),
                              formats.empty() ? " none" : formats));
  }
}

void GlFramebuffer::bind() {
  std::vector<GLenum> buffers;
  for (std::size_t i = 0; i < colors_.size(); ++i)
    buffers.push_back(colors_[i] ? GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i) : GL_NONE);
  glNamedFramebufferDrawBuffers(id_, static_cast<GLsizei>(buffers.size()), buffers.data());
  if (buffers.empty()) glNamedFramebufferDrawBuffer(id_, GL_NONE);
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glViewport(0, 0, width_, height_);
}

void GlFramebuffer::bind(std::initializer_list<int> draw_attachments) {
  std::vector<GLenum> buffers;
  for (int index : draw_attachments) {
    if (!color_texture(index))
      throw GlError(fmt::format("framebuffer '{}': no colour attachment {} to draw to", name_, index));
    buffers.push_back(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(index));
  }
  if (buffers.empty()) {
    glNamedFramebufferDrawBuffer(id_, GL_NONE);
  } else {
    glNamedFramebufferDrawBuffers(id_, static_cast<GLsizei>(buffers.size()), buffers.data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glViewport(0, 0, width_, height_);
}

void GlFramebuffer::unbind() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

// Clears go through glClearTexImage: unlike glClearNamedFramebuffer* they address the attachment
// itself (not a draw-buffer slot) and ignore the colour/depth masks and the scissor test. A float
// clear of an integer attachment, or the reverse, is a GlError.
void GlFramebuffer::clear_attachment(int index, bool integer, GLenum format, GLenum type, const void* value) {
  const GlTexture2D* t = color_texture(index);
  if (!t) throw GlError(fmt::format("framebuffer '{}': no colour attachment {} to clear", name_, index));
  if (t->format_info().integer != integer)
    throw GlError(fmt::format("framebuffer '{}': colour attachment {} is {}, clear it with {}", name_, index,
                              t->format_info().name, integer ? "floats" : "integers"));
  glClearTexImage(t->id(), levels_[static_cast<std::size_t>(index)], format, type, value);
}

void GlFramebuffer::clear_depth(float depth) {
  if (!depth_) throw GlError(fmt::format("framebuffer '{}': no depth attachment to clear", name_));
  if (depth_->format_info().pixel_format == GL_DEPTH_STENCIL) {
    const double clamped = std::clamp(static_cast<double>(depth), 0.0, 1.0);
    const GLuint packed = static_cast<GLuint>(std::lround(clamped * 16777215.0)) << 8;
    glClearTexImage(depth_->id(), depth_level_, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8, &packed);
  } else {
    glClearTexImage(depth_->id(), depth_level_, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  }
}

const GlTexture2D* GlFramebuffer::color_texture(int index) const {
  if (index < 0 || static_cast<std::size_t>(index) >= colors_.size()) return nullptr;
  return colors_[static_cast<std::size_t>(index)];
}

}  // namespace oqbench
