#include "renderer/oq/frame/frame_pass.hpp"

#include "oq_shaders.hpp"
#include "renderer/gl/shader_assembly.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <utility>

namespace oqbench::oq {

GlShaderProgram fullscreen_program(const char* fragment_name, const ShaderDefines& defines,
                                   const std::vector<const char*>& shared_parts) {
  std::vector<const char*> parts = {"frame_layout.glsl", "frame_hits.glsl", "frame_common.glsl"};
  parts.insert(parts.end(), shared_parts.begin(), shared_parts.end());
  return GlShaderProgram::graphics(fragment_name,
                                   {GL_VERTEX_SHADER, "fullscreen.vert.glsl", shader_source("fullscreen.vert.glsl")},
                                   {GL_FRAGMENT_SHADER, fragment_name, assemble_shader(parts, fragment_name)}, defines);
}

void set_frame_view(const GlShaderProgram& p, const FrameView& v) {
  p.set("u_inverse_view_projection", v.inverse_view_projection);
  p.set("u_size", v.size);
  p.set("u_cam_org", v.cam_org);
  p.set("u_cam_w", v.cam_w);
  p.set("u_cam_du", v.cam_du);
  p.set("u_cam_dv", v.cam_dv);
  const std::pair<const char*, glm::dvec3> doubles[] = {
      {"u_cam_w_d", v.cam_w_d}, {"u_cam_du_d", v.cam_du_d}, {"u_cam_dv_d", v.cam_dv_d}};
  for (const auto& [name, d] : doubles)  // GlShaderProgram::set has no double overloads
    if (const GLint at = p.uniform_location(name); at >= 0) glProgramUniform3d(p.id(), at, d.x, d.y, d.z);
  p.set("u_light", v.light);
  p.set("u_scene_diagonal", v.scene_diagonal);
  p.set("u_offset_scale", v.offset_scale);
}

void draw_fullscreen() { glDrawArrays(GL_TRIANGLES, 0, 3); }

glm::mat4 frame_view_projection(const PinholeCamera& camera, bool reversed_z) {
  // World to eye space without the translation: the rows are the unit right, up and backward
  // vectors of the camera's own rays (PinholeCamera's forward and pixel steps). Not
  // PinholeCamera::view(): glm::lookAt(eye, eye + forward, up) takes the view direction from
  // (eye + forward) - eye, which far from the origin keeps only the float steps of the eye's
  // coordinates (0.0625 at 1e6: the G-buffer looked up to 10 degrees away from the rays), and its
  // translation cancels terms of the eye's magnitude in the vertex shader.
  const glm::vec3 w = camera.forward();
  const glm::vec3 r = glm::normalize(camera.du());
  const glm::vec3 u = glm::normalize(camera.dv());
  glm::mat4 rotation(1.f);
  for (int i = 0; i < 3; ++i) {
    rotation[i][0] = r[i];
    rotation[i][1] = u[i];
    rotation[i][2] = -w[i];
  }
  const glm::mat4 flip = glm::scale(glm::mat4(1.f), glm::vec3(1.f, -1.f, 1.f));
  if (!reversed_z) return flip * camera.projection() * rotation;
  const float f = 1.f / std::tan(glm::radians(camera.pose().fov_y_deg) * 0.5f);
  glm::mat4 p(0.f);
  p[0][0] = f * float(camera.height()) / float(camera.width());
  p[1][1] = f;
  p[2][3] = -1.f;
  p[3][2] = camera.pose().near;
  return flip * p * rotation;
}

}  // namespace oqbench::oq
