#version 450 core
// G-buffer pass: the scene rasterized from the camera. The projection is flipped in y so that
// framebuffer row y holds image row y (y = 0 the top row), like every pass of the OQ method.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_material;
uniform mat4 u_view_projection;
out vec3 v_position;
out vec3 v_normal;
flat out uint v_material;
void main() {
  v_position = a_position;
  v_normal = a_normal;
  v_material = a_material;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
