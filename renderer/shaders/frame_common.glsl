// Shared by the full-screen passes of the frame path (assembled after "#version 450 core",
// frame_layout.glsl and frame_hits.glsl): the G-buffer, and the surface seen at a pixel.
//
// The surface at a pixel comes from one of two sources (OqParams::frame_surface, the define
// EXACT_SURFACE):
//   exact   (EXACT_SURFACE 1, the default): the camera ray of the pixel is intersected with the
//           triangle it hits first among those the G-buffer rasterized there and around it (ids
//           R32UI, resolved by the visibility pass: visible_triangle), and the point, the geometric
//           and shading normals and the material are those of the CPU's surface_point (renderer/
//           shading/phong.cpp): the same surface, to float rounding, that every other method
//           shades and starts its shadow rays from.
//   gbuffer (EXACT_SURFACE 0, the thesis): the position is reconstructed from the depth buffer
//           through the inverse view-projection, the normal, diffuse and specular colours come from
//           the G-buffer's channels, and the geometric normal is not known (the shading normal
//           stands in for it). Its position error grows with the square of the distance (24-bit
//           depth, near 0.01: about 6.5 mm per depth step at 33 units), see docs.
layout(binding = DEPTH_UNIT) uniform sampler2D u_depth;
layout(binding = NORMAL_UNIT) uniform sampler2D u_normal;
layout(binding = DIFFUSE_UNIT) uniform sampler2D u_diffuse;
layout(binding = SPECULAR_UNIT) uniform sampler2D u_specular;
layout(binding = TRIANGLE_UNIT) uniform usampler2D u_triangle;  // Scene triangle id (EXACT_SURFACE or reflections)
uniform mat4 u_inverse_view_projection;  // of the flipped projection the G-buffer used (eye-relative)
uniform ivec2 u_size;
uniform vec3 u_cam_org;  // PinholeCamera: origin, forward, pixel steps
uniform vec3 u_cam_w;
uniform vec3 u_cam_du;
uniform vec3 u_cam_dv;
// The same camera in double (PinholeCamera's own vectors, from which direction_d builds the ground
// truth's camera rays): the exact surface's barycentrics come from these rays, in double.
uniform dvec3 u_cam_w_d;
uniform dvec3 u_cam_du_d;
uniform dvec3 u_cam_dv_d;

#if EXACT_SURFACE
bool background(ivec2 px) { return texelFetch(u_triangle, px, 0).r == 0xFFFFFFFFu; }
#else
bool background(ivec2 px) { return texelFetch(u_depth, px, 0).r >= 1.0; }
#endif

vec3 world_position(ivec2 px) {
  const float d = texelFetch(u_depth, px, 0).r;
  const vec3 ndc = vec3((vec2(px) + 0.5) / vec2(u_size) * 2.0 - 1.0, d * 2.0 - 1.0);
  const vec4 w = u_inverse_view_projection * vec4(ndc, 1.0);
  return w.xyz / w.w + u_cam_org;
}

vec3 decode_normal(vec2 e) {
  return vec3(sin(e.x) * cos(e.y), sin(e.x) * sin(e.y), cos(e.x));
}

// PinholeCamera's direction through the pixel centre (the order of pair_common.glsl's).
vec3 camera_direction(ivec2 px) {
  precise float sx = float(px.x) + 0.5 - 0.5 * float(u_size.x);
  precise float sy = 0.5 * float(u_size.y) - float(px.y) - 0.5;
  precise vec3 d = u_cam_w + sx * u_cam_du + sy * u_cam_dv;
  precise float len2 = d.x * d.x + d.y * d.y + d.z * d.z;
  return d * (1.0 / sqrt(len2));
}

// PinholeCamera::direction_d: truth's camera ray through the pixel centre, in double.
dvec3 camera_direction_d(ivec2 px) {
  precise double sx = double(px.x) + 0.5lf - 0.5lf * double(u_size.x);
  precise double sy = 0.5lf * double(u_size.y) - double(px.y) - 0.5lf;
  precise dvec3 d = u_cam_w_d + sx * u_cam_du_d + sy * u_cam_dv_d;
  precise double len2 = d.x * d.x + d.y * d.y + d.z * d.z;
  return d * (1.0lf / sqrt(len2));
}

// The barycentrics of truth's camera ray on the plane of Scene triangle `tri`: Moller-Trumbore in
// double from the float corners and eye (their differences are exact in double), so u and v are
// those truth computes (its watertight test, also in double) to far below a float's rounding, and
// round to the same floats: the point rebuilt from them (surface_at) is then the CPU's
// hit_position bit for bit, at any distance from the origin. (In float, u and v carry errors of
// about 2^-24 relative; the point's terms have the magnitude of its coordinates, so far from the
// origin those errors moved it by a float step there: 0.0625 at 1e6, where a step decides
// whether a shadow ray clears an edge.) False when the ray is parallel to the plane.
bool camera_barycentrics(uint tri, dvec3 dir, out float u, out float v) {
  const dvec3 a = dvec3(corner_position(tri, 0u));
  const dvec3 e1 = dvec3(corner_position(tri, 1u)) - a;
  const dvec3 e2 = dvec3(corner_position(tri, 2u)) - a;
  const dvec3 pv = cross(dir, e2);
  const double det = dot(e1, pv);
  u = v = 0.0;
  if (det == 0.0lf) return false;
  const dvec3 s = dvec3(u_cam_org) - a;
  const dvec3 q = cross(s, e1);
  u = float(dot(s, pv) / det);
  v = float(dot(dir, q) / det);
  return true;
}

// Moller-Trumbore of a camera ray with Scene triangle `tri`: false when the ray is parallel to it.
// In float: it only chooses among the rasterized triangles (visible_triangle); the point comes from
// camera_barycentrics.
bool ray_triangle(uint tri, vec3 dir, out float u, out float v, out float t) {
  const vec3 a = corner_position(tri, 0u);
  const vec3 e1 = corner_position(tri, 1u) - a;
  const vec3 e2 = corner_position(tri, 2u) - a;
  const vec3 pv = cross(dir, e2);
  const float det = dot(e1, pv);
  u = v = t = 0.0;
  if (det == 0.0) return false;
  const float inv = 1.0 / det;
  const vec3 s = u_cam_org - a;
  const vec3 q = cross(s, e1);
  u = dot(s, pv) * inv;
  v = dot(dir, q) * inv;
  t = dot(e2, q) * inv;
  return true;
}

bool inside(float u, float v, float t) { return u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0; }

// The camera ray of the pixel on the triangle u_triangle holds there: its id and barycentrics.
// False for the background (no id) and for a ray parallel to the triangle.
bool camera_hit(ivec2 px, out uint tri, out float u, out float v) {
  tri = texelFetch(u_triangle, px, 0).r;
  u = v = 0.0;
  return tri != 0xFFFFFFFFu && camera_barycentrics(tri, camera_direction_d(px), u, v);
}

// The triangle the pixel's camera ray hits first, from the rasterized ids in u_triangle (the
// visibility pass of the exact surface writes it; the later passes read it as their u_triangle).
// Rasterization decides coverage on its snapped subpixel grid and by its fill rule, a ray by the
// triangle itself: near edges the two can differ (the ray misses the rasterized triangle, or a
// nearer triangle covers the neighbouring pixel centres but not this one; on Conference's thin
// chair tubes ~1,000 pixels of 786,432). The triangle the ray does hit first is then nearly always
// rasterized at a neighbour, so this is the nearest of the 3x3 neighbourhood's triangles that the
// ray hits (the rasterized one when the ray hits none; no id for the background).
#ifndef MISS_SLACK
#define MISS_SLACK 1e-3
#endif
uint visible_triangle(ivec2 px) {
  const uint centre = texelFetch(u_triangle, px, 0).r;
  if (centre == 0xFFFFFFFFu) return centre;
  const vec3 dir = camera_direction(px);
  float u, v, t;
  uint tri = centre;
  // A neighbour's triangle replaces the centre's when the ray hits it nearer than the centre's
  // triangle, or, where the ray misses the centre's triangle, nearer than (or about as near as) the
  // centre's plane: a missed centre stands for a triangle next to it that covers no pixel centre
  // (small or thin), so a hit far behind it is not taken.
  float best = uintBitsToFloat(0x7F800000u);
  if (ray_triangle(centre, dir, u, v, t) && t > 0.0) best = inside(u, v, t) ? t : t * (1.0 + MISS_SLACK);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const uint id = texelFetch(u_triangle, clamp(px + ivec2(dx, dy), ivec2(0), u_size - 1), 0).r;
      if (id == 0xFFFFFFFFu || id == centre) continue;
      if (ray_triangle(id, dir, u, v, t) && inside(u, v, t) && t < best) {
        best = t;
        tri = id;
      }
    }
  return tri;
}

// The surface a pixel shows, from the source above.
struct FrameSurface {
  vec3 p;          // the point
  vec3 n;          // unit shading normal (on ng's side)
  vec3 ng;         // unit geometric normal on the viewer's side (gbuffer: the shading normal)
  vec3 kd, ks;     // diffuse and specular colours
  float ns;        // Phong exponent
  bool degenerate; // zero-area triangle (no shadow ray, as make_shadow_rays)
};

bool frame_surface(ivec2 px, out FrameSurface f) {
#if EXACT_SURFACE
  uint tri;
  float u, v;
  if (!camera_hit(px, tri, u, v)) return false;
  const Surface s = surface_at(tri, u, v, u_cam_org);
  const GpuMaterial m = materials[triangle_material(tri)];
  f.p = s.p;
  f.n = s.n;
  f.ng = s.ng;
  f.kd = m.kd_d.rgb;
  f.ks = m.ks_ns.rgb;
  f.ns = m.ks_ns.a;
  f.degenerate = s.degenerate;
#else
  if (background(px)) return false;
  f.p = world_position(px);
  f.n = normalize(decode_normal(texelFetch(u_normal, px, 0).rg));
  f.ng = f.n;
  f.kd = texelFetch(u_diffuse, px, 0).rgb;
  const vec4 ks = texelFetch(u_specular, px, 0);
  f.ks = ks.rgb;
  f.ns = ks.a * 1000.0;
  f.degenerate = false;
#endif
  return true;
}

// Only the diffuse colour of the pixel's surface (the composite's ambient term), without
// intersecting the camera ray again; false for the background.
bool frame_diffuse(ivec2 px, out vec3 kd) {
  kd = vec3(0.0);
  if (background(px)) return false;
#if EXACT_SURFACE
  kd = materials[triangle_material(texelFetch(u_triangle, px, 0).r)].kd_d.rgb;
#else
  kd = texelFetch(u_diffuse, px, 0).rgb;
#endif
  return true;
}

// The direct (diffuse + specular) Phong term of renderer/shading/phong.cpp at a lit surface.
vec3 direct_light(FrameSurface f, vec3 light) {
  const vec3 l = normalize(light - f.p);
  vec3 c = f.kd * max(0.0, dot(f.n, l));
  if (f.ns > 0.0 && (f.ks.r > 0.0 || f.ks.g > 0.0 || f.ks.b > 0.0)) {
    const vec3 r = reflect(-l, f.n);
    c += f.ks * pow(max(0.0, dot(r, normalize(u_cam_org - f.p))), f.ns);
  }
  return c;
}
