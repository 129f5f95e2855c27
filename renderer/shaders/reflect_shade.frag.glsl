// Adds one bounce's reflected light (blended: ONE, ONE): throughput x (the hit's own term, clamped
// Phong lit where its shadow ray reached the light, times the material's direct weight), or
// throughput x the environment where the reflection ray left the scene (the CPU Whitted
// tracer's composite, renderer/whitted/whitted_tracer.cpp).
uniform vec3 u_light;
uniform float u_ambient;
uniform vec3 u_environment;
layout(binding = RAYS_ORG_UNIT) uniform sampler2D u_rays_org;
layout(binding = RAYS_DIR_UNIT) uniform sampler2D u_rays_dir;
layout(binding = HITS_UNIT) uniform usampler2D u_hits;
layout(binding = THROUGHPUT_UNIT) uniform sampler2D u_throughput;
layout(binding = SHADOW_ORG_UNIT) uniform sampler2D u_shadow_org;   // the shadow rays at these hits
layout(binding = SHADOW_DIR_UNIT) uniform sampler2D u_shadow_dir;
layout(binding = SHADOW_HITS_UNIT) uniform usampler2D u_shadow_hits;
layout(location = 0) out vec4 o_color;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const vec4 o = texelFetch(u_rays_org, px, 0);
  const vec4 d = texelFetch(u_rays_dir, px, 0);
  if (!(d.w >= o.w)) discard;
  const vec3 w = texelFetch(u_throughput, px, 0).rgb;
  const uvec4 h = texelFetch(u_hits, px, 0);
  if (h.r == 0xFFFFFFFFu) {
    o_color = vec4(w * u_environment, 0.0);
    return;
  }
  const GpuMaterial m = materials[triangle_material(h.r)];
  const Surface s = surface_at(h.r, uintBitsToFloat(h.g), uintBitsToFloat(h.b), o.xyz);
  const vec4 so = texelFetch(u_shadow_org, px, 0);
  const vec4 sd = texelFetch(u_shadow_dir, px, 0);
  const bool lit = sd.w >= so.w && texelFetch(u_shadow_hits, px, 0).r == 0xFFFFFFFFu;
  const vec3 local = clamp(phong(m, s, u_light, u_ambient, lit), 0.0, 1.0);
  o_color = vec4(w * m.optics.x * local, 0.0);
}
