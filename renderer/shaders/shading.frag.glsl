// Phong pass: direct diffuse + specular light of the point light at every G-buffer pixel (the
// ambient term and the shadows are added by the composite).
uniform vec3 u_eye;
uniform vec3 u_light;
layout(location = 0) out vec4 o_direct;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (background(px)) {
    o_direct = vec4(0.0);
    return;
  }
  const vec3 p = world_position(px);
  const vec3 n = normalize(decode_normal(texelFetch(u_normal, px, 0).rg));
  const vec3 l = normalize(u_light - p);
  const vec3 v = normalize(u_eye - p);
  const vec4 kd = texelFetch(u_diffuse, px, 0);
  const vec4 ks = texelFetch(u_specular, px, 0);
  const float ndl = max(dot(n, l), 0.0);
  const vec3 r = reflect(-l, n);
  const float shininess = ks.a * 1000.0;
  const float spec = ndl > 0.0 && shininess > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
  o_direct = vec4(kd.rgb * ndl + ks.rgb * spec, 1.0);
}
