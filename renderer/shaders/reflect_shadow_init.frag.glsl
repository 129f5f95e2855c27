// Shadow rays at the hits of one bounce's reflection rays (as the CPU Whitted tracer makes them:
// make_shadow_rays' rule with the reflection ray's origin as the eye): where the hit material
// takes direct light and its surface faces the light, origin offset along the geometric normal
// on the incoming side, direction = light - origin, tnear 0, tfar 1 - 1e-4. Else inactive.
uniform vec3 u_light;
layout(binding = RAYS_ORG_UNIT) uniform sampler2D u_rays_org;   // the bounce's reflection rays
layout(binding = RAYS_DIR_UNIT) uniform sampler2D u_rays_dir;
layout(binding = HITS_UNIT) uniform usampler2D u_hits;      // and their hits
layout(location = 0) out vec4 o_origin;
layout(location = 1) out vec4 o_direction;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  o_origin = vec4(0.0);
  o_direction = vec4(0.0, 0.0, 1.0, -1.0);
  const uvec4 h = texelFetch(u_hits, px, 0);
  if (h.r == 0xFFFFFFFFu) return;
  const vec4 o = texelFetch(u_rays_org, px, 0);
  const vec4 d = texelFetch(u_rays_dir, px, 0);
  if (!(d.w >= o.w)) return;
  const GpuMaterial m = materials[triangle_material(h.r)];
  if (m.optics.y == 0.0) return;
  const Surface s = surface_at(h.r, uintBitsToFloat(h.g), uintBitsToFloat(h.b), o.xyz);
  if (s.degenerate || !(dot(s.ng, u_light - s.p) > 0.0)) return;
  const vec3 org = offset_origin(s.p, s.ng);
  o_origin = vec4(org, 0.0);
  o_direction = vec4(u_light - org, 1.0 - 1.0e-4);
}
