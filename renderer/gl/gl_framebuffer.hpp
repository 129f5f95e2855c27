#pragma once
// A framebuffer object over GlTexture2D attachments: several colour attachments and one depth
// attachment, all of one size. The textures are not owned and must outlive the framebuffer.
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <glm/glm.hpp>

#include <initializer_list>
#include <string>
#include <type_traits>
#include <vector>

namespace oqbench {

class GlFramebuffer {
 public:
  // `name` appears in error messages ("framebuffer 'gbuffer' incomplete: ...").
  explicit GlFramebuffer(std::string name = "framebuffer");
  ~GlFramebuffer();
  GlFramebuffer(GlFramebuffer&& other) noexcept;
  GlFramebuffer& operator=(GlFramebuffer&& other) noexcept;
  GlFramebuffer(const GlFramebuffer&) = delete;
  GlFramebuffer& operator=(const GlFramebuffer&) = delete;

  GLuint id() const { return id_; }
  const std::string& name() const { return name_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Attaches level `level` of `texture` as GL_COLOR_ATTACHMENT0 + index (colour formats only) or
  // as the depth (depth-stencil) attachment. Throws GlError on a size mismatch with earlier ones.
  void attach_color(int index, const GlTexture2D& texture, int level = 0);
  void attach_depth(const GlTexture2D& texture, int level = 0);
  // Removes a colour attachment (e.g. to reuse the framebuffer with fewer outputs).
  void detach_color(int index);

  // Throws GlError "framebuffer '<name>' incomplete: GL_FRAMEBUFFER_INCOMPLETE_..." unless complete.
  void check_complete() const;

  // Binds as GL_FRAMEBUFFER with every attached colour attachment as draw buffer (in index order,
  // fragment output location i -> attachment i) and sets the viewport to the full size.
  void bind();
  // Binds with only the listed colour attachments drawn (output location k -> the k-th listed
  // attachment); an empty list draws no colour (depth only / occlusion queries).
  void bind(std::initializer_list<int> draw_attachments);
  static void unbind();  // back to framebuffer 0

  // Clears of single attachments, independent of the draw buffers, masks and scissor test. The
  // colour value (glm::vec4 for float and normalized formats, glm::uvec4 / glm::ivec4 for unsigned
  // and signed integer ones) is converted to the attachment's format; float clears of integer
  // attachments (and the reverse) throw GlError.
  template <typename T>
  void clear_color(int index, const glm::vec<4, T>& value) {
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, unsigned> || std::is_same_v<T, int>);
    constexpr bool integer = !std::is_same_v<T, float>;
    constexpr GLenum type = std::is_same_v<T, float> ? GL_FLOAT : std::is_same_v<T, int> ? GL_INT : GL_UNSIGNED_INT;
    clear_attachment(index, integer, integer ? GL_RGBA_INTEGER : GL_RGBA, type, &value[0]);
  }
  void clear_depth(float depth = 1.0f);

  // The texture attached at colour `index` (nullptr if none) / the depth texture.
  const GlTexture2D* color_texture(int index) const;
  const GlTexture2D* depth_texture() const { return depth_; }

 private:
  void adopt_size(const GlTexture2D& texture, int level);
  // glClearTexImage of colour attachment `index`, whose format must be integer or not as `integer`.
  void clear_attachment(int index, bool integer, GLenum format, GLenum type, const void* value);
  void release();
  GLuint id_ = 0;
  std::string name_;
  int width_ = 0;
  int height_ = 0;
  std::vector<const GlTexture2D*> colors_;  // by attachment index; nullptr where none
  std::vector<int> levels_;                 // the attached mip level, by attachment index
  const GlTexture2D* depth_ = nullptr;
  int depth_level_ = 0;
};

}  // namespace oqbench
