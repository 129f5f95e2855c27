// Shadow rays at the hits of one bounce's reflection rays (as the CPU Whitted tracer makes them:
// make_shadow_rays' rule with the reflection ray's origin as the eye; shadow_ray_init.glsl): where
// the hit material takes direct light and its surface faces the light, origin offset along the
// geometric normal on the incoming side, direction = light - origin, tnear 0, tfar 1 - 1e-4.
// Else inactive.
layout(binding = RAYS_ORG_UNIT) uniform sampler2D u_rays_org;   // the bounce's reflection rays
layout(binding = RAYS_DIR_UNIT) uniform sampler2D u_rays_dir;
layout(binding = HITS_UNIT) uniform usampler2D u_hits;      // and their hits
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  write_no_shadow_ray();
  const uvec4 h = texelFetch(u_hits, px, 0);
  if (h.r == 0xFFFFFFFFu) return;
  const vec4 o = texelFetch(u_rays_org, px, 0);
  const vec4 d = texelFetch(u_rays_dir, px, 0);
  if (!(d.w >= o.w)) return;
  const GpuMaterial m = materials[triangle_material(h.r)];
  if (m.optics.y == 0.0) return;
  const Surface s = surface_at(h.r, uintBitsToFloat(h.g), uintBitsToFloat(h.b), o.xyz);
  if (s.degenerate || !faces_light(s.p, s.ng)) return;
  write_shadow_ray(offset_origin(s.p, s.ng));
}
