// Shared by the full-screen passes of the frame path (assembled after "#version 450 core"):
// reading the G-buffer back and reconstructing the world position from the depth.
layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_diffuse;
layout(binding = 3) uniform sampler2D u_specular;
uniform mat4 u_inverse_view_projection;  // of the flipped projection the G-buffer used
uniform ivec2 u_size;

bool background(ivec2 px) { return texelFetch(u_depth, px, 0).r >= 1.0; }

vec3 world_position(ivec2 px) {
  const float d = texelFetch(u_depth, px, 0).r;
  const vec3 ndc = vec3((vec2(px) + 0.5) / vec2(u_size) * 2.0 - 1.0, d * 2.0 - 1.0);
  const vec4 w = u_inverse_view_projection * vec4(ndc, 1.0);
  return w.xyz / w.w;
}

vec3 decode_normal(vec2 e) {
  return vec3(sin(e.x) * cos(e.y), sin(e.x) * sin(e.y), cos(e.x));
}
