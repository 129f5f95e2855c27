// Secondary-ray initialisation: one shadow ray per lit G-buffer pixel, origin = the reconstructed
// position pushed along the (viewer-side) normal by the shared offset rule
//   eps = 1e-5 * scene diagonal + 64 ulp(max |p_i|)        (renderer/core/secondary_rays.hpp)
// plus the position error of a 24-bit depth at that distance; direction = light - origin,
// tnear = 0, tfar = 1 - 1e-4. Background and unlit pixels get inactive rays (tfar < tnear).
uniform vec3 u_eye;
uniform vec3 u_light;
uniform float u_scene_diagonal;
uniform float u_depth_error;  // (far - near) / (near * far) / 2^24: view-depth error per z^2
layout(location = 0) out vec4 o_origin;
layout(location = 1) out vec4 o_direction;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  o_origin = vec4(0.0);
  o_direction = vec4(0.0, 0.0, 1.0, -1.0);
  if (background(px)) return;
  const vec3 p = world_position(px);
  const vec3 n = normalize(decode_normal(texelFetch(u_normal, px, 0).rg));
  if (!(dot(n, u_light - p) > 0.0)) return;
  const vec3 ap = abs(p);
  const float m = max(max(ap.x, ap.y), ap.z);
  const float ulp = uintBitsToFloat(floatBitsToUint(m) + 1u) - m;
  const float dist = length(p - u_eye);
  const float eps = 1.0e-5 * u_scene_diagonal + 64.0 * ulp + 4.0 * u_depth_error * dist * dist;
  const vec3 o = p + eps * n;
  o_origin = vec4(o, 0.0);
  o_direction = vec4(u_light - o, 1.0 - 1.0e-4);
}
