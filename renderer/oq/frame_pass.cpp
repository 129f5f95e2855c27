#include "renderer/oq/frame_pass.hpp"

#include "oq_shaders.hpp"
#include "renderer/oq/shader_assembly.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace oqbench::oq {

GlShaderProgram fullscreen_program(const char* fragment_name, const ShaderDefines& defines) {
  return GlShaderProgram::graphics(
      fragment_name, {GL_VERTEX_SHADER, "fullscreen.vert.glsl", shader_source("fullscreen.vert.glsl")},
      {GL_FRAGMENT_SHADER, fragment_name,
       assemble_shader({"frame_layout.glsl", "frame_hits.glsl", "frame_common.glsl"}, fragment_name)},
      defines);
}

void set_frame_view(const GlShaderProgram& p, const FrameView& v) {
  p.set("u_inverse_view_projection", v.inverse_view_projection);
  p.set("u_size", v.size);
  p.set("u_cam_org", v.cam_org);
  p.set("u_cam_w", v.cam_w);
  p.set("u_cam_du", v.cam_du);
  p.set("u_cam_dv", v.cam_dv);
  p.set("u_light", v.light);
  p.set("u_scene_diagonal", v.scene_diagonal);
  p.set("u_offset_scale", v.offset_scale);
}

void draw_fullscreen() { glDrawArrays(GL_TRIANGLES, 0, 3); }

glm::mat4 frame_view_projection(const PinholeCamera& camera, bool reversed_z) {
  const glm::mat4 flip = glm::scale(glm::mat4(1.f), glm::vec3(1.f, -1.f, 1.f));
  if (!reversed_z) return flip * camera.projection() * camera.view();
  const float f = 1.f / std::tan(glm::radians(camera.pose().fov_y_deg) * 0.5f);
  glm::mat4 p(0.f);
  p[0][0] = f * float(camera.height()) / float(camera.width());
  p[1][1] = f;
  p[2][3] = -1.f;
  p[3][2] = camera.pose().near;
  return flip * p * camera.view();
}

}  // namespace oqbench::oq
