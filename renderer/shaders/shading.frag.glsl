// Phong pass: the direct diffuse + specular light of the point light at every G-buffer pixel (the
// ambient term and the shadows are added by the composite).
uniform vec3 u_light;
layout(location = 0) out vec4 o_direct;
void main() {
  FrameSurface f;
  o_direct = vec4(0.0);
  if (!frame_surface(ivec2(gl_FragCoord.xy), f)) return;
  o_direct = vec4(direct_light(f, u_light), 1.0);
}
