#pragma once
// What every full-screen pass of the frame path shares: the program built from fullscreen.vert.glsl
// and a fragment body after the shared frame files (frame_layout.glsl, frame_hits.glsl,
// frame_common.glsl, and any the pass names), the frame's view (camera, light, scene size) as uniforms, the draw of one
// screen-covering triangle, and the G-buffer's view-projection.
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/gl/gl_shader_program.hpp"

#include <glm/glm.hpp>

#include <vector>

namespace oqbench::oq {

// `shared_parts`: more shared files, after the frame files (e.g. shadow_ray_init.glsl).
GlShaderProgram fullscreen_program(const char* fragment_name, const ShaderDefines& defines,
                                   const std::vector<const char*>& shared_parts = {});

// The uniforms of frame_common.glsl, the same for every pass of a frame.
struct FrameView {
  glm::mat4 inverse_view_projection{1.f};
  glm::ivec2 size{0};
  glm::vec3 cam_org{0.f}, cam_w{0.f}, cam_du{0.f}, cam_dv{0.f};
  // PinholeCamera::forward_d, du_d, dv_d, from which direction_d builds truth's camera rays
  glm::dvec3 cam_w_d{0.0}, cam_du_d{0.0}, cam_dv_d{0.0};
  glm::vec3 light{0.f};
  float scene_diagonal = 0.f;
  float offset_scale = 1.f;  // ShadingParams::ray_offset_scale
};
void set_frame_view(const GlShaderProgram& program, const FrameView& view);

// glDrawArrays of the full-screen triangle (fullscreen.vert.glsl needs no vertex attributes).
void draw_fullscreen();

// The G-buffer's view-projection, flipped in y (framebuffer row = image row), of positions relative
// to the eye (p - camera.origin(), which the vertex shader subtracts in float: one rounding of the
// difference, so the rasterized image is as precise 1e6 from the origin as beside it); its rotation
// is that of the camera's rays (PinholeCamera's forward and pixel steps). The thesis's G-buffer:
// the camera's near/far projection into a 24-bit depth buffer. reversed_z (the exact
// surface): reversed Z with an infinite far plane into a 32-bit float depth buffer (depth = near /
// view distance with glClipControl's [0, 1] depth range), whose relative precision is about 2^-24
// at every distance, so that the depth test keeps the nearest of two surfaces a hair apart, as
// the ray tracers do, and nothing far away is clipped.
glm::mat4 frame_view_projection(const PinholeCamera& camera, bool reversed_z);

}  // namespace oqbench::oq
