// Final blend: ambient + the direct light where the shadow ray reached the light, plus the light
// of the reflection bounces (when the frame has any), clamped like the CPU Whitted composite.
layout(binding = 4) uniform sampler2D u_direct;
layout(binding = 5) uniform usampler2D u_shadow_hits;  // the shadow pairing's hit target
layout(binding = 6) uniform sampler2D u_reflected;     // sum of the reflection bounces
uniform bool u_reflections;
uniform vec3 u_ambient;
uniform vec3 u_background;
layout(location = 0) out vec4 o_color;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (background(px)) {
    o_color = vec4(u_background, 1.0);
    return;
  }
  const vec3 kd = texelFetch(u_diffuse, px, 0).rgb;
  const bool occluded = texelFetch(u_shadow_hits, px, 0).r != 0xFFFFFFFFu;
  const vec3 direct = occluded ? vec3(0.0) : texelFetch(u_direct, px, 0).rgb;
  vec3 c = clamp(u_ambient * kd + direct, 0.0, 1.0);
  if (u_reflections) c += texelFetch(u_reflected, px, 0).rgb;
  o_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
