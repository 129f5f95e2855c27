// Reflection-ray initialisation of bounce u_bounce, on the GPU: bounce 0 from the G-buffer (the
// camera ray of the pixel meets the rasterized triangle, whose id the G-buffer holds), bounce
// k > 0 from the hits of bounce k - 1's reflection rays (their textures and hit target, the
// other ping-pong pair). A ray is made where the hit material reflects (renderer/shading/
// optical_properties.hpp's mapping, precomputed per material) and the throughput stays at or
// above u_min_throughput; origin offset to the incident side by the shared rule, tnear 0,
// tfar +inf, unit direction. Everything else gets an inactive ray (tfar < tnear).
uniform int u_bounce;
uniform float u_min_throughput;
layout(binding = RAYS_ORG_UNIT) uniform sampler2D u_prev_org;         // bounce k - 1: (org, tnear)
layout(binding = RAYS_DIR_UNIT) uniform sampler2D u_prev_dir;         //               (dir, tfar)
layout(binding = HITS_UNIT) uniform usampler2D u_prev_hits;       //               (id, u, v, t bits)
layout(binding = THROUGHPUT_UNIT) uniform sampler2D u_prev_throughput; //               rgb
layout(location = 0) out vec4 o_origin;
layout(location = 1) out vec4 o_direction;
layout(location = 2) out vec4 o_throughput;

bool incoming_hit(ivec2 px, out uint tri, out float u, out float v, out vec3 from, out vec3 dir,
                  out vec3 throughput) {
  tri = 0u;
  u = v = 0.0;
  from = dir = throughput = vec3(0.0);
  if (u_bounce == 0) {
    from = u_cam_org;
    dir = camera_direction(px);
    throughput = vec3(1.0);
    return camera_hit(px, tri, u, v);
  }
  const uvec4 h = texelFetch(u_prev_hits, px, 0);
  if (h.r == 0xFFFFFFFFu) return false;
  const vec4 o = texelFetch(u_prev_org, px, 0);
  const vec4 d = texelFetch(u_prev_dir, px, 0);
  if (!(d.w >= o.w)) return false;
  tri = h.r;
  u = uintBitsToFloat(h.g);
  v = uintBitsToFloat(h.b);
  from = o.xyz;
  dir = normalize(d.xyz);
  throughput = texelFetch(u_prev_throughput, px, 0).rgb;
  return true;
}

void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  o_origin = vec4(0.0);
  o_direction = vec4(0.0, 0.0, 1.0, -1.0);
  o_throughput = vec4(0.0);
  uint tri;
  float u, v;
  vec3 from, dir, throughput;
  if (!incoming_hit(px, tri, u, v, from, dir, throughput)) return;
  const Surface s = surface_at(tri, u, v, from);
  vec3 rdir, w;
  if (!reflection(s, materials[triangle_material(tri)], dir, rdir, w)) return;
  w *= throughput;
  if (!(max(max(w.r, w.g), w.b) >= u_min_throughput)) return;
  const vec3 incident_side = dot(dir, s.outward) < 0.0 ? s.outward : -s.outward;
  o_origin = vec4(offset_origin(s.p, incident_side), 0.0);
  o_direction = vec4(rdir, uintBitsToFloat(0x7F800000u));
  o_throughput = vec4(w, 1.0);
}
