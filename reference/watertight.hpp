#pragma once
// Double-precision ray kernels of the ground truth.
//  - Ray/triangle: the watertight test of Woop, Benthin and Wald, "Watertight Ray/Triangle
//    Intersection", JCGT 2(1), 2013: the vertices are sheared into a ray space whose z axis is the
//    ray's dominant axis, and the 2D edge functions are evaluated there, so a ray through an
//    edge or vertex shared by two triangles hits at least one of them. Edge functions that come out
//    exactly 0 are recomputed with an error-free product (FMA), as the paper's higher-precision
//    fallback. Triangles with zero determinant (degenerate or seen edge-on) are missed.
//  - Ray/box: slab test in double with the far distance scaled by 1 + 2 gamma(3) (Ize, "Robust
//    BVH Ray Traversal", JCGT 2(2), 2013) so rounding can never make it miss a box the exact ray
//    hits. Zero direction components give infinite reciprocals; the resulting NaN (0 * inf, for
//    an origin exactly on a slab plane) is ignored by the comparisons, which treats the ray as
//    inside that closed slab.
#include <glm/glm.hpp>

#include <cmath>
#include <limits>

namespace oqbench::truth {

// A ray prepared for both kernels.
struct PreparedRay {
  glm::dvec3 org, dir, inv;
  int kx = 0, ky = 1, kz = 2;     // ray-space axes (kz dominant)
  double sx = 0, sy = 0, sz = 0;  // shear constants
  bool valid = false;             // false for a zero direction: hits nothing

  PreparedRay(const glm::dvec3& o, const glm::dvec3& d) : org(o), dir(d), inv(1.0 / d.x, 1.0 / d.y, 1.0 / d.z) {
    const glm::dvec3 a = glm::abs(d);
    kz = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
    if (!(a[kz] > 0.0) || !std::isfinite(a[kz])) return;
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (d[kz] < 0.0) std::swap(kx, ky);  // keeps the winding of the projected triangle
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0 / d[kz];
    valid = true;
  }
};

// 2 gamma(3) for double rounding (u = 2^-53): the relative slack of the far slab distance.
inline constexpr double kSlabSlack = 2.0 * (3.0 * 0x1p-53) / (1.0 - 3.0 * 0x1p-53);

// Whether the ray meets box [lo, hi] within [tmin, tmax]; if so, t_entry = its entry distance.
// The caller's tmax (e.g. the closest hit so far) gets the same slack as the slab distances.
inline bool intersect_box(const PreparedRay& r, const glm::vec3& lo, const glm::vec3& hi, double tmin, double tmax,
                          double& t_entry) {
  tmax *= 1.0 + kSlabSlack;
  for (int a = 0; a < 3; ++a) {
    const double t0 = (double(lo[a]) - r.org[a]) * r.inv[a];
    const double t1 = (double(hi[a]) - r.org[a]) * r.inv[a];
    const bool flip = r.inv[a] < 0.0;
    const double tn = flip ? t1 : t0;
    const double tf = (flip ? t0 : t1) * (1.0 + kSlabSlack);
    // A NaN tn/tf fails both comparisons and leaves the interval as it is.
    if (tn > tmin) tmin = tn;
    if (tf < tmax) tmax = tf;
  }
  t_entry = tmin;
  // An entry at +inf (origin outside a slab the ray runs parallel to) is a miss.
  return tmin <= tmax && tmin < std::numeric_limits<double>::infinity();
}

// a*b - c*d with one rounding error at most (Kahan's algorithm with FMA): its sign is exact.
inline double diff_of_products(double a, double b, double c, double d) {
  const double cd = c * d;
  const double err = std::fma(-c, d, cd);
  return std::fma(a, b, -cd) + err;
}

struct TriangleHit {
  double t, u, v;  // u, v: barycentrics of corners 1 and 2
};

// Watertight intersection with triangle (a, b, c); true and `hit` when t lies in (tmin, tmax).
inline bool intersect_triangle(const PreparedRay& r, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                               double tmin, double tmax, TriangleHit& hit) {
  const glm::dvec3 A = a - r.org, B = b - r.org, C = c - r.org;
  const double ax = A[r.kx] - r.sx * A[r.kz], ay = A[r.ky] - r.sy * A[r.kz];
  const double bx = B[r.kx] - r.sx * B[r.kz], by = B[r.ky] - r.sy * B[r.kz];
  const double cx = C[r.kx] - r.sx * C[r.kz], cy = C[r.ky] - r.sy * C[r.kz];
  double U = cx * by - cy * bx;
  double V = ax * cy - ay * cx;
  double W = bx * ay - by * ax;
  if (U == 0.0 || V == 0.0 || W == 0.0) {  // on an edge in double: decide exactly
    U = diff_of_products(cx, by, cy, bx);
    V = diff_of_products(ax, cy, ay, cx);
    W = diff_of_products(bx, ay, by, ax);
  }
  if ((U < 0.0 || V < 0.0 || W < 0.0) && (U > 0.0 || V > 0.0 || W > 0.0)) return false;
  const double det = U + V + W;
  if (det == 0.0) return false;
  const double T = U * (r.sz * A[r.kz]) + V * (r.sz * B[r.kz]) + W * (r.sz * C[r.kz]);
  const double t = T / det;
  if (!(t > tmin && t < tmax)) return false;
  hit = {t, V / det, W / det};
  return true;
}

}  // namespace oqbench::truth
