#pragma once
// The full frame of the thesis on top of the pairing: G-buffer (depth 24, normal RG16F spherical,
// diffuse RGBA8, specular RGBA8, optical properties RGB16F), Phong shading with the world position
// reconstructed from depth, shadow-ray initialisation into RGBA32F origin/direction textures
// (RGB32F is not a colour-renderable format GL requires; the 4th channel carries tnear / tfar),
// the shadow rays cast through the pairing straight from those textures, and the composite.
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/oq/oq_method.hpp"

namespace oq {

class OqFramePath {
 public:
  // Uses the method's context, scene and pairing; built for the method's current resolution.
  explicit OqFramePath(OqMethod& method);
  ~OqFramePath();
  OqFramePath(const OqFramePath&) = delete;
  OqFramePath& operator=(const OqFramePath&) = delete;

  FrameImage render(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats);

  // The optical-properties format actually used (RGB16F, or RGBA16F where RGB16F is not
  // renderable on the driver).
  TextureFormat optical_format() const { return optical_.format(); }

 private:
  OqMethod& m_;
  int width_, height_;
  GlTexture2D depth_, normal_, diffuse_, specular_, optical_;
  GlTexture2D direct_, shadow_org_, shadow_dir_, color_;
  GlFramebuffer gbuffer_fbo_{"oq-gbuffer"}, shading_fbo_{"oq-shading"}, ray_init_fbo_{"oq-ray-init"},
      composite_fbo_{"oq-composite"};
  GlShaderProgram gbuffer_, shading_, ray_init_, composite_;
  GlBuffer vertices_, materials_;
  GLuint scene_vao_ = 0, empty_vao_ = 0;
  GLsizei vertex_count_ = 0;
};

}  // namespace oq
