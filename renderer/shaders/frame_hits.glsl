// Secondary-ray hits in the frame path (assembled after frame_layout.glsl, before frame_common.glsl):
// the scene's corners, normals and materials, the surface at a hit (as renderer/shading/phong.cpp's
// surface_point), the shared offset rule (renderer/core/secondary_rays.hpp), the Phong term and
// the Fresnel reflectance (renderer/shading/fresnel.cpp), so the GPU shades reflected hits as the
// CPU Whitted tracer does.
layout(std430, binding = MATERIAL_BINDING) readonly buffer MaterialBuffer { GpuMaterial materials[]; };
// The G-buffer's vertex buffer: 8 floats per corner (position, normal, material id bits, pad),
// corners 3t .. 3t+2 of Scene triangle t.
layout(std430, binding = VERTEX_BINDING) readonly buffer VertexBuffer { float vertex_data[]; };

uniform float u_scene_diagonal;
uniform float u_offset_scale;  // [render] ray_offset_scale: 1 is the exact rule

vec3 corner_position(uint tri, uint k) {
  const uint b = uint(VERTEX_FLOATS) * (3u * tri + k);
  return vec3(vertex_data[b], vertex_data[b + 1u], vertex_data[b + 2u]);
}
vec3 corner_normal(uint tri, uint k) {
  const uint b = uint(VERTEX_FLOATS) * (3u * tri + k) + 3u;
  return vec3(vertex_data[b], vertex_data[b + 1u], vertex_data[b + 2u]);
}
uint triangle_material(uint tri) { return floatBitsToUint(vertex_data[uint(VERTEX_FLOATS) * 3u * tri + 6u]); }

struct Surface {
  vec3 p;        // from the corners and barycentrics
  vec3 v;        // unit, towards where the ray came from
  vec3 ng;       // unit geometric normal on the viewer's side
  vec3 n;        // unit shading normal, on ng's side
  vec3 outward;  // unit winding normal (e1 x e2), zero if degenerate
  bool degenerate;
};

Surface surface_at(uint tri, float u, float v, vec3 from) {
  const vec3 a = corner_position(tri, 0u);
  const vec3 b = corner_position(tri, 1u);
  const vec3 c = corner_position(tri, 2u);
  Surface s;
  precise vec3 p = (1.0 - u - v) * a + u * b + v * c;  // hit_position's order: the CPU's bits
  s.p = p;
  s.v = normalize(from - s.p);
  const vec3 g = cross(b - a, c - a);
  const float gl = length(g);
  s.degenerate = !(gl > 0.0);
  s.outward = s.degenerate ? vec3(0.0) : g / gl;
  s.ng = s.degenerate ? s.v : s.outward;
  if (dot(s.ng, s.v) < 0.0) s.ng = -s.ng;
  const float w = 1.0 - u - v;
  vec3 n = w * corner_normal(tri, 0u) + u * corner_normal(tri, 1u) + v * corner_normal(tri, 2u);
  const float nl = length(n);
  n = nl > 0.0 ? n / nl : s.ng;
  if (dot(n, s.ng) < 0.0) n = -n;
  s.n = n;
  return s;
}

// eps = scale * (1e-5 * scene diagonal + 64 ulp(max |p_i|)), along the unit normal n: the CPU's
// offset_epsilon and offset_origin, operation for operation (precise: no fused multiply-add, which
// would round p + eps n otherwise than the CPU). 64 float steps of the largest coordinate hold at
// any magnitude: they exceed the point's own rounding (a few steps) wherever it lies.
vec3 offset_origin(vec3 p, vec3 n) {
  const vec3 ap = abs(p);
  const float m = max(max(ap.x, ap.y), ap.z);
  precise float ulp = uintBitsToFloat(floatBitsToUint(m) + 1u) - m;
  precise float eps = u_offset_scale * (1.0e-5 * u_scene_diagonal + 64.0 * ulp);
  precise vec3 o = p + eps * n;
  return o;
}

bool faces_light(Surface s, vec3 light) { return dot(s.ng, normalize(light - s.p)) > 0.0; }

vec3 phong(GpuMaterial m, Surface s, vec3 light, float ambient, bool lit) {
  vec3 c = ambient * m.kd_d.rgb;
  if (!lit) return c;
  const vec3 l = normalize(light - s.p);
  c += m.kd_d.rgb * max(0.0, dot(s.n, l));
  if (m.ks_ns.a > 0.0 && (m.ks_ns.r > 0.0 || m.ks_ns.g > 0.0 || m.ks_ns.b > 0.0)) {
    const vec3 r = reflect(-l, s.n);
    c += m.ks_ns.rgb * pow(max(0.0, dot(r, s.v)), m.ks_ns.a);
  }
  return c;
}

float fresnel_dielectric(float cos_i, float n1, float n2) {
  const double ci = clamp(double(cos_i), 0.0lf, 1.0lf);
  const double si = sqrt(max(0.0lf, 1.0lf - ci * ci));
  const double st = double(n1) / double(n2) * si;
  if (st >= 1.0lf) return 1.0;
  const double ct = sqrt(max(0.0lf, 1.0lf - st * st));
  const double s_den = n1 * ci + n2 * ct;
  const double p_den = n2 * ci + n1 * ct;
  if (!(s_den > 0.0lf) || !(p_den > 0.0lf)) return 1.0;
  const double rs = (n1 * ci - n2 * ct) / s_den;
  const double rp = (n2 * ci - n1 * ct) / p_den;
  return float(clamp(0.5lf * (rs * rs + rp * rp), 0.0lf, 1.0lf));
}

// The reflected ray at a hit of a ray travelling along unit `incident` (renderer/shading/
// scatter.cpp): direction about the shading normal unless that goes below the triangle, weight
// mirror (x R with Fresnel, the ray entering when it travels against the winding normal).
// Returns false when the material does not reflect.
bool reflection(Surface s, GpuMaterial m, vec3 incident, out vec3 dir, out vec3 weight) {
  weight = m.mirror_fresnel.rgb;
  dir = vec3(0.0);
  if (s.degenerate || !(weight.r > 0.0 || weight.g > 0.0 || weight.b > 0.0)) return false;
  const bool entering = dot(incident, s.outward) < 0.0;
  const vec3 ng = entering ? s.outward : -s.outward;
  const vec3 ns = dot(s.n, ng) < 0.0 ? -s.n : s.n;
  dir = reflect(incident, ns);
  if (!(dot(dir, ng) > 0.0)) dir = reflect(incident, ng);
  dir = normalize(dir);
  const float ior = m.mirror_fresnel.a;
  if (ior > 0.0) {
    const float n1 = entering ? 1.0 : ior;
    const float n2 = entering ? ior : 1.0;
    weight *= fresnel_dielectric(-dot(incident, ns), n1, n2);
  }
  return true;
}
