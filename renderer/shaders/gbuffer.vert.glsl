#version 450 core
// G-buffer pass: the scene rasterized from the camera. The projection is flipped in y so that
// framebuffer row y holds image row y (y = 0 the top row), like every pass of the OQ method.
// Positions are taken relative to the eye before the view-projection (which has no translation:
// frame_pass.hpp's frame_view_projection): one rounding of the difference, so far from the origin
// the rasterized triangles stay where the camera's rays meet them (a world-space view matrix
// cancels terms of the eye's magnitude: at 1e6 its float steps of 0.0625 moved vertices by pixels).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_material;
uniform mat4 u_view_projection;
uniform vec3 u_eye;
out vec3 v_position;  // relative to the eye
out vec3 v_normal;
flat out uint v_material;
void main() {
  precise vec3 p = a_position - u_eye;
  v_position = p;
  v_normal = a_normal;
  v_material = a_material;
  gl_Position = u_view_projection * vec4(p, 1.0);
}
