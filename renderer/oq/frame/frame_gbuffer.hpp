#pragma once
// The frame path's G-buffer: the scene rasterized once from the camera into depth, normal (RG16F
// spherical), diffuse (RGBA8), specular (RGBA8), and only where the ray plan has mirror or glass
// channels the optical properties (RGB16F, or RGBA16F where the driver cannot render RGB16F), plus
// the triangle id (R32UI) with the exact surface or where reflection rays need it. Its textures
// count in GpuPool::gbuffer, its vertex and material buffers in GpuPool::scene. With the exact surface (OqParams::frame_surface, the default) the depth
// is reversed-Z 32-bit float (frame_view_projection) and a visibility pass then corrects each
// pixel's triangle id where rasterization and the pixel's ray disagree: the nearest triangle of
// the 3x3 neighbourhood's ids that the ray hits (visibility.frag.glsl). The full-screen passes
// after it read it all through bind_inputs() (the units of frame_layout.glsl).
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/gl/gl_vertex_array.hpp"
#include "renderer/gl/pass_clock.hpp"
#include "renderer/oq/frame/frame_pass.hpp"
#include "renderer/oq/oq_params.hpp"

namespace oqbench::oq {

// Which of the optional channels a G-buffer has.
struct FrameGBufferChannels {
  bool exact = true;          // the exact surface (above): float depth and the visibility pass
  bool triangle_ids = false;  // triangle ids without the exact surface too (reflection rays)
  bool optical = false;       // optical properties (the plan's "mirror", "transparency", "ior")
};

class FrameGBuffer {
 public:
  // depth: the depth format (OqParams::frame_depth; reversed Z only with a float depth and the
  // exact surface).
  FrameGBuffer(const Scene& scene, int width, int height, const FrameGBufferChannels& channels,
               FrameDepth depth = FrameDepth::Auto);

  // Rasterizes the scene (and, exact, resolves each pixel's triangle), timed as "gbuffer".
  void render(const PinholeCamera& camera, const FrameView& view, PassClock& clock);
  // For a full-screen pass: depth test off, the empty vertex array, the G-buffer's textures, the
  // (resolved) triangle ids and the scene's vertex and material buffers bound.
  void bind_inputs() const;

  bool reversed_z() const { return reversed_z_; }
  // The relative depth step of the depth format (2^-24 for 24-bit and float, 2^-16 for 16-bit).
  double depth_step() const { return depth_.format() == TextureFormat::Depth16 ? 0x1p-16 : 0x1p-24; }
  // The optical-properties format (meaningful only when has_optical()).
  TextureFormat optical_format() const { return optical_.format(); }
  bool has_optical() const { return bool(optical_); }
  bool has_triangle_ids() const { return bool(triangle_); }

 private:
  void create_targets(const FrameGBufferChannels& channels, TextureFormat depth_format);
  void upload_scene(const Scene& scene);
  void rasterize(const glm::mat4& view_projection, const glm::vec3& eye);
  void resolve_visibility(const FrameView& view);

  int width_, height_;
  bool reversed_z_;
  GlTexture2D depth_, normal_, diffuse_, specular_, optical_;
  GlTexture2D triangle_;  // rasterized triangle ids (exact surface or reflections)
  GlTexture2D visible_;   // exact surface: the triangle each pixel's ray hits first
  GlFramebuffer gbuffer_fbo_{"oq-gbuffer"}, visibility_fbo_{"oq-visibility"};
  GlShaderProgram gbuffer_, visibility_;
  GlBuffer vertices_, materials_;  // frame_layout.glsl's VERTEX_BINDING / MATERIAL_BINDING
  GlVertexArray scene_vao_, empty_vao_;
  GLsizei vertex_count_ = 0;
};

}  // namespace oqbench::oq
