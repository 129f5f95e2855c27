// Shared by the pair passes of the OQ method (query and render): rays, the BVH in an SSBO, the
// triangles in BVH order, and the robust ray/box and ray/triangle tests. The C++ side assembles
//   "#version 450 core" + defines + bvh_node.glsl + pair_layout.glsl + this file + the stage's file
// with the defines RAY_SOURCE_CAMERA (1: primary rays generated from the camera uniforms, 0: rays
// read from the origin/direction textures), ANY_HIT (1: shadow rays, 0: closest hit),
// GPU_COUNTERS (1: count ray-box and ray-triangle tests with atomics), QUERY_STRIDE (1: every ray
// is queried) and ROBUST_NUMERICS (1, exact; 0: the plain float tests, an approximation).
//
// Framebuffer row y holds image row y (y = 0 the TOP row of the image, as in RayImage and
// PinholeCamera): nothing is flipped anywhere, the read-back rows come out in image order.

// The scene (GpuBvhNode: bvh_node.glsl; GpuTriangle and the binding points: pair_layout.glsl).
layout(std430, binding = NODE_BINDING) readonly buffer NodeBuffer { GpuBvhNode nodes[]; };
layout(std430, binding = TRIANGLE_BINDING) readonly buffer TriangleBuffer { GpuTriangle triangles[]; };

#if GPU_COUNTERS
// 64-bit counters as (low, high) pairs: box tests at BOX_TESTS_COUNTER, triangle tests at
// TRIANGLE_TESTS_COUNTER.
layout(std430, binding = COUNTER_BINDING) buffer CounterBuffer { uint counters[COUNTER_WORDS]; };
void count_tests(uint which, uint n) {
  if (n == 0u) return;
  const uint old = atomicAdd(counters[which], n);
  if (old + n < old) atomicAdd(counters[which + 1u], 1u);  // carry into the high word
}
#else
void count_tests(uint which, uint n) {}
#endif
const uint kBoxTests = uint(BOX_TESTS_COUNTER);
const uint kTriangleTests = uint(TRIANGLE_TESTS_COUNTER);

float positive_infinity() { return uintBitsToFloat(0x7F800000u); }

// The depth snapshot (GlPairPasses): the depth (hit distance x u_depth_scale; 0: an any-hit ray
// occluded; 1: nothing yet) of the render rounds drawn before this pass, kept with the early-out
// (u_early_out: its skips) or the batched queries (their depth test); 1.0 where none is kept.
uniform int u_early_out;
uniform int u_snapshot;
layout(binding = SNAPSHOT_UNIT) uniform sampler2D u_snapshot_depth;
float snapshot_depth(ivec2 px) { return u_snapshot != 0 ? texelFetch(u_snapshot_depth, px, 0).r : 1.0; }

struct Ray {
  vec3 org;
  float tnear;
  vec3 dir;
  float tfar;
};

#if RAY_SOURCE_CAMERA
// PinholeCamera: dir = normalize(forward + (x + 0.5 - W/2) du + (H/2 - y - 0.5) dv), evaluated in
// the same order as the C++ code and without fused multiply-adds.
uniform vec3 u_cam_org;
uniform vec3 u_cam_w;
uniform vec3 u_cam_du;
uniform vec3 u_cam_dv;
uniform ivec2 u_size;
bool load_ray(ivec2 px, out Ray r) {
  precise float sx = float(px.x) + 0.5 - 0.5 * float(u_size.x);
  precise float sy = 0.5 * float(u_size.y) - float(px.y) - 0.5;
  precise vec3 d = u_cam_w + sx * u_cam_du + sy * u_cam_dv;
  precise float len2 = d.x * d.x + d.y * d.y + d.z * d.z;
  precise float inv_len = 1.0 / sqrt(len2);
  r.org = u_cam_org;
  r.dir = d * inv_len;
  r.tnear = 0.0;
  r.tfar = positive_infinity();
  return true;
}
#else
// RayImage uploaded as two RGBA32F textures: (org, tnear) and (dir, tfar). Inactive rays have
// tfar < tnear; a zero direction hits nothing either.
layout(binding = RAY_ORG_UNIT) uniform sampler2D u_ray_org;
layout(binding = RAY_DIR_UNIT) uniform sampler2D u_ray_dir;
bool load_ray(ivec2 px, out Ray r) {
  const vec4 o = texelFetch(u_ray_org, px, 0);
  const vec4 d = texelFetch(u_ray_dir, px, 0);
  r.org = o.xyz;
  r.tnear = o.w;
  r.dir = d.xyz;
  r.tfar = d.w;
  return r.tfar >= r.tnear && (r.dir.x != 0.0 || r.dir.y != 0.0 || r.dir.z != 0.0);
}
#endif

// Conservative slab test (Ize, "Robust BVH Ray Traversal", JCGT 2013): the far slab distances get
// a relative slack, and since GPU reciprocals may be approximate and the triangle test rounds too,
// the box is also padded by ~8 float ulps of the largest coordinate involved. Zero direction
// components are handled explicitly (the slab is all or nothing), so no 0 * inf NaN arises.
// Returns the entry distance (a lower bound of the distance of any hit inside the box).
const float kFarSlack = 1.0 + 4.0e-6;
const float kNearSlack = 1.0 - 4.0e-6;
bool ray_box(Ray r, vec3 lo, vec3 hi, out float entry) {
#if !ROBUST_NUMERICS
  // The plain slab test: no padding, no slack, zero direction components through 1 / 0 = inf
  // (a ray inside a face plane gives 0 * inf = NaN there).
  const vec3 inv = 1.0 / r.dir;
  const vec3 ta = (lo - r.org) * inv, tb = (hi - r.org) * inv;
  const vec3 tmin = min(ta, tb), tmax = max(ta, tb);
  const float near = max(r.tnear, max(tmin.x, max(tmin.y, tmin.z)));
  const float far = min(r.tfar, min(tmax.x, min(tmax.y, tmax.z)));
  entry = near;
  return near <= far;
#endif
  const vec3 m = max(max(abs(lo), abs(hi)), abs(r.org));
  const float pad = 1.0e-6 * max(max(m.x, m.y), m.z) + 1.0e-30;
  lo -= vec3(pad);
  hi += vec3(pad);
  float t0 = r.tnear;
  float t1 = r.tfar;
  for (int a = 0; a < 3; ++a) {
    if (r.dir[a] == 0.0) {
      if (r.org[a] < lo[a] || r.org[a] > hi[a]) return false;
      continue;
    }
    const float inv = 1.0 / r.dir[a];
    const float ta = (lo[a] - r.org[a]) * inv;
    const float tb = (hi[a] - r.org[a]) * inv;
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb) * kFarSlack);
  }
  entry = t0 > 0.0 ? t0 * kNearSlack : t0;
  return t0 <= t1;
}

// The watertight ray/triangle test of Woop, Benthin and Wald (JCGT 2013) in float: vertices are
// sheared into the ray's space (z = the dominant direction axis) and the 2D edge functions decide;
// `precise` forbids fused multiply-adds so that an edge shared by two triangles gives exactly
// opposite values. Edge functions that are exactly 0 are recomputed in double from the same
// float inputs (products of floats are exact in double), as the paper prescribes.
struct RayShear {
  int kx, ky, kz;
  vec3 s;  // Sx, Sy, Sz
};
RayShear ray_shear(vec3 d) {
  const vec3 a = abs(d);
  RayShear sh;
  sh.kz = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
  sh.kx = sh.kz == 2 ? 0 : sh.kz + 1;
  sh.ky = sh.kx == 2 ? 0 : sh.kx + 1;
  if (d[sh.kz] < 0.0) {  // keeps the winding of the projected triangle
    const int t = sh.kx;
    sh.kx = sh.ky;
    sh.ky = t;
  }
  sh.s = vec3(d[sh.kx] / d[sh.kz], d[sh.ky] / d[sh.kz], 1.0 / d[sh.kz]);
  return sh;
}

// Hit with t in (r.tnear, tmax); u, v are the barycentrics of corners b and c.
bool ray_triangle(Ray r, RayShear sh, vec3 a, vec3 b, vec3 c, float tmax, out float t, out float u,
                  out float v) {
  precise vec3 A = a - r.org;
  precise vec3 B = b - r.org;
  precise vec3 C = c - r.org;
  precise float ax = A[sh.kx] - sh.s.x * A[sh.kz];
  precise float ay = A[sh.ky] - sh.s.y * A[sh.kz];
  precise float bx = B[sh.kx] - sh.s.x * B[sh.kz];
  precise float by = B[sh.ky] - sh.s.y * B[sh.kz];
  precise float cx = C[sh.kx] - sh.s.x * C[sh.kz];
  precise float cy = C[sh.ky] - sh.s.y * C[sh.kz];
  precise float U = cx * by - cy * bx;
  precise float V = ax * cy - ay * cx;
  precise float W = bx * ay - by * ax;
  if (ROBUST_NUMERICS != 0 && (U == 0.0 || V == 0.0 || W == 0.0)) {
    precise double du = double(cx) * double(by) - double(cy) * double(bx);
    precise double dv = double(ax) * double(cy) - double(ay) * double(cx);
    precise double dw = double(bx) * double(ay) - double(by) * double(ax);
    U = float(du);
    V = float(dv);
    W = float(dw);
  }
  if ((U < 0.0 || V < 0.0 || W < 0.0) && (U > 0.0 || V > 0.0 || W > 0.0)) return false;
  precise float det = U + V + W;
  if (det == 0.0) return false;
  precise float T = U * (sh.s.z * A[sh.kz]) + V * (sh.s.z * B[sh.kz]) + W * (sh.s.z * C[sh.kz]);
  const float inv_det = 1.0 / det;
  t = T * inv_det;
  if (!(t > r.tnear && t < tmax)) return false;
  u = V * inv_det;
  v = W * inv_det;
  return true;
}
