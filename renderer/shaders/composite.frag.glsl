// Final blend: ambient + the direct light where the pixel's shadow ray is active and reached the
// light (make_shadow_rays' rule: no active ray, no light), plus the light of the reflection
// bounces (when the frame has any), clamped like the CPU Whitted composite.
layout(binding = DIRECT_UNIT) uniform sampler2D u_direct;
layout(binding = PRIMARY_SHADOW_HITS_UNIT) uniform usampler2D u_shadow_hits;  // the shadow pairing's hit target
layout(binding = RAYS_ORG_UNIT) uniform sampler2D u_shadow_org;    // the shadow rays of bounce 0
layout(binding = RAYS_DIR_UNIT) uniform sampler2D u_shadow_dir;
layout(binding = REFLECTED_UNIT) uniform sampler2D u_reflected;     // sum of the reflection bounces
uniform bool u_reflections;
uniform vec3 u_ambient;
uniform vec3 u_background;
layout(location = 0) out vec4 o_color;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  vec3 kd;
  if (!frame_diffuse(px, kd)) {
    o_color = vec4(u_background, 1.0);
    return;
  }
  const bool has_ray = texelFetch(u_shadow_dir, px, 0).w >= texelFetch(u_shadow_org, px, 0).w;
  const bool lit = has_ray && texelFetch(u_shadow_hits, px, 0).r == 0xFFFFFFFFu;
  const vec3 direct = lit ? texelFetch(u_direct, px, 0).rgb : vec3(0.0);
  vec3 c = clamp(u_ambient * kd + direct, 0.0, 1.0);
  if (u_reflections) c += texelFetch(u_reflected, px, 0).rgb;
  o_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
