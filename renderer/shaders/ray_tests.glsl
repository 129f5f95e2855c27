// The ray record and the robust ray/box and ray/triangle tests in float, shared by the OQ method's
// pair passes (pair_common.glsl) and the GL traversal kernels (reference/gl_kernels), so that both
// decide every ray-box and ray-triangle test the same way. Needs the define ROBUST_NUMERICS (1,
// exact; 0: the plain float tests, the OQ method's approximate setting).

float positive_infinity() { return uintBitsToFloat(0x7F800000u); }

// std430 lays it out as C++'s oqbench::Ray (32 bytes), so a RayImage uploads as it is.
struct Ray {
  vec3 org;
  float tnear;
  vec3 dir;
  float tfar;
};

// Whether a ray is cast at all: inactive rays have tfar < tnear, and a zero direction hits nothing.
bool ray_is_castable(Ray r) { return r.tfar >= r.tnear && (r.dir.x != 0.0 || r.dir.y != 0.0 || r.dir.z != 0.0); }

// Conservative slab test (Ize, "Robust BVH Ray Traversal", JCGT 2013): the far slab distances get
// a relative slack, and since GPU reciprocals may be approximate and the triangle test rounds too,
// the box is also padded by ~8 float ulps of the largest coordinate involved. Zero direction
// components are handled explicitly (the slab is all or nothing), so no 0 * inf NaN arises.
// Returns the entry distance (a lower bound of the distance of any hit inside the box).
const float kFarSlack = 1.0 + 4.0e-6;
const float kNearSlack = 1.0 - 4.0e-6;

// A ray made ready for many slab tests: its direction's reciprocals, taken once (the traversal
// kernels test two boxes a node). ray_box_prepared gives the answers ray_box gives, bit for bit:
// the same operations on the same values.
struct BoxRay {
  vec3 org;
  vec3 inv;    // 1 / dir per component (unused where dir is 0)
  bvec3 zero;  // the components where dir is 0
};
BoxRay box_ray(Ray r) {
  BoxRay b;
  b.org = r.org;
  b.zero = equal(r.dir, vec3(0.0));
  for (int a = 0; a < 3; ++a) b.inv[a] = b.zero[a] ? 0.0 : 1.0 / r.dir[a];
  return b;
}
bool ray_box_prepared(BoxRay b, float tnear, float tfar, vec3 lo, vec3 hi, out float entry) {
  const vec3 m = max(max(abs(lo), abs(hi)), abs(b.org));
  const float pad = 1.0e-6 * max(max(m.x, m.y), m.z) + 1.0e-30;
  lo -= vec3(pad);
  hi += vec3(pad);
  float t0 = tnear;
  float t1 = tfar;
  entry = t0;
  for (int a = 0; a < 3; ++a) {
    if (b.zero[a]) {
      if (b.org[a] < lo[a] || b.org[a] > hi[a]) return false;
      continue;
    }
    const float ta = (lo[a] - b.org[a]) * b.inv[a];
    const float tb = (hi[a] - b.org[a]) * b.inv[a];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb) * kFarSlack);
  }
  entry = t0 > 0.0 ? t0 * kNearSlack : t0;
  return t0 <= t1;
}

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
  return ray_box_prepared(box_ray(r), r.tnear, r.tfar, lo, hi, entry);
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
