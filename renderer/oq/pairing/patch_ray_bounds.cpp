#include "renderer/oq/pairing/patch_ray_bounds.hpp"

#include "renderer/oq/pairing/active_pixel_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oqbench::oq {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The box is padded by this fraction of its largest coordinate magnitude (the GPU slab test pads
// by 1e-6) and the t range widened by this fraction, so that rounding never culls a real hit.
constexpr double kPad = 1e-4;

}  // namespace

void RayBundle::grow(const glm::dvec3& org, const glm::dvec3& dir, double tnear, double tfar) {
  if (empty) {
    org_lo = org_hi = org;
    dir_lo = dir_hi = dir;
    t0 = tnear;
    t1 = tfar;
    empty = false;
    return;
  }
  org_lo = glm::min(org_lo, org);
  org_hi = glm::max(org_hi, org);
  dir_lo = glm::min(dir_lo, dir);
  dir_hi = glm::max(dir_hi, dir);
  t0 = std::min(t0, tnear);
  t1 = std::max(t1, tfar);
}

void RayBundle::grow(const RayBundle& b) {
  if (b.empty) return;
  grow(b.org_lo, b.dir_lo, b.t0, b.t1);
  grow(b.org_hi, b.dir_hi, b.t0, b.t1);
}

// Per axis, the points of the bundle at parameter t >= 0 lie in [org_lo + t dir_lo, org_hi + t dir_hi].
// That interval meets the box's slab [lo, hi] iff org_lo + t dir_lo <= hi and org_hi + t dir_hi >= lo:
// two half-lines in t. The bundle may hit the box iff their intersection over the three axes meets
// [t0, t1]. (Relaxing to per-axis choices of origin and direction only ever says "may hit" more.)
bool RayBundle::may_hit(const Bounds& box) const {
  if (empty || box.empty()) return false;
  glm::dvec3 lo(box.lo), hi(box.hi);
  const glm::dvec3 m = glm::max(glm::abs(lo), glm::abs(hi));
  const double pad = kPad * std::max({m.x, m.y, m.z, 1e-30});
  lo -= pad;
  hi += pad;
  const double span = std::max(std::abs(t0), std::abs(std::isfinite(t1) ? t1 : t0));
  double ta = std::max(0.0, t0 - kPad * span), tb = std::isfinite(t1) ? t1 * (1.0 + kPad) + kPad * span : kInf;
  // a + t b <= c  (b = 0: a <= c)
  auto at_most = [&](double a, double b, double c) {
    if (b > 0.0)
      tb = std::min(tb, (c - a) / b);
    else if (b < 0.0)
      ta = std::max(ta, (c - a) / b);
    else if (a > c)
      tb = -kInf;
  };
  for (int k = 0; k < 3; ++k) {
    at_most(org_lo[k], dir_lo[k], hi[k]);     // the lowest point is not above the slab
    at_most(-org_hi[k], -dir_hi[k], -lo[k]);  // the highest point is not below it
  }
  return ta <= tb;
}

PatchRayBounds PatchRayBounds::from_camera(const ScreenPatchHierarchy& sph, const PinholeCamera& camera) {
  PatchRayBounds out;
  out.bundles_.resize(sph.size());
  const glm::dvec3 eye(camera.origin());
  const glm::dvec3 w(camera.forward()), du(camera.du()), dv(camera.dv());
  // The unnormalized direction through pixel centre (x, y) is linear in (x, y).
  auto dir = [&](int x, int y) {
    const double sx = double(x) + 0.5 - 0.5 * double(camera.width());
    const double sy = 0.5 * double(camera.height()) - double(y) - 0.5;
    return w + sx * du + sy * dv;
  };
  for (std::size_t i = 0; i < sph.size(); ++i) {
    const ScreenPatch& p = sph.patch(i);
    if (p.empty()) continue;
    RayBundle& b = out.bundles_[i];
    for (int y : {p.y0, p.y1 - 1})
      for (int x : {p.x0, p.x1 - 1}) b.grow(eye, dir(x, y), 0.0, kInf);
  }
  return out;
}

PatchRayBounds PatchRayBounds::from_rays(const ScreenPatchHierarchy& sph, const RayImage& rays) {
  PatchRayBounds out;
  out.bundles_.resize(sph.size());
  for (const std::uint32_t leaf : sph.leaves()) {
    const ScreenPatch& p = sph.patch(leaf);
    RayBundle& b = out.bundles_[leaf];
    for (int y = p.y0; y < p.y1 && y < rays.height; ++y)
      for (int x = p.x0; x < p.x1 && x < rays.width; ++x) {
        const Ray& r = rays.at(x, y);
        if (ray_is_castable(r)) b.grow(glm::dvec3(r.org), glm::dvec3(r.dir), double(r.tnear), double(r.tfar));
      }
  }
  out.fill_parents(sph);
  return out;
}

void PatchRayBounds::fill_parents(const ScreenPatchHierarchy& sph) {
  // Children have larger indices than their parent: one pass from the end.
  for (std::size_t i = sph.size(); i-- > 0;) {
    if (sph.is_leaf(i)) continue;
    const ScreenPatchHierarchy::Children ch = sph.children(i);
    RayBundle& b = bundles_[i];
    b = RayBundle{};
    for (int k = 0; k < ch.count; ++k) b.grow(bundles_[ch.index[std::size_t(k)]]);
  }
}

}  // namespace oqbench::oq
