#pragma once
// Conservative bounds of the live rays of every screen patch, for culling pairs on the CPU before
// any query. For patch p, every point o + t d of every live ray of p lies in
//
//     { o + t d : o in [org_lo, org_hi], d in [dir_lo, dir_hi], t in [t0, t1] }  (per axis)
//
// A BVH node whose box that set misses (RayBundle::may_hit, interval arithmetic on the slab test,
// the box padded well beyond the GPU test's own padding) is hit by no ray of the patch: its query
// would pass no sample, so the pair is invisible without a query, and a visible leaf of that pair
// has nothing left to render. Camera rays: the eye and the four corner directions of the patch
// (d is linear in the pixel, so their box holds every direction of the patch); rays known on the
// CPU: the boxes of each leaf patch's live rays, inner patches the union of their children.
#include "renderer/core/bounds.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace oqbench::oq {

struct RayBundle {
  glm::dvec3 org_lo{0.0}, org_hi{0.0};  // box of the origins
  glm::dvec3 dir_lo{0.0}, dir_hi{0.0};  // box of the directions (not necessarily unit)
  double t0 = 0.0, t1 = 0.0;            // the rays' t range (tnear .. tfar)
  bool empty = true;                    // no live ray

  void grow(const glm::dvec3& org, const glm::dvec3& dir, double tnear, double tfar);
  void grow(const RayBundle& b);
  // False only when no ray of the bundle can meet `box` (conservative: true when unsure).
  bool may_hit(const Bounds& box) const;
};

class PatchRayBounds {
 public:
  PatchRayBounds() = default;
  // The camera's rays (every pixel live, t from 0 to infinity).
  static PatchRayBounds from_camera(const ScreenPatchHierarchy& sph, const PinholeCamera& camera);
  // Rays on the CPU, one per pixel of the SPH's image (rays.width x rays.height); inactive rays
  // and rays that cannot be cast (ray_is_castable) are left out.
  static PatchRayBounds from_rays(const ScreenPatchHierarchy& sph, const RayImage& rays);

  std::size_t size() const { return bundles_.size(); }
  const RayBundle& bundle(std::size_t patch) const { return bundles_[patch]; }
  bool may_hit(std::size_t patch, const Bounds& box) const { return bundles_[patch].may_hit(box); }

 private:
  void fill_parents(const ScreenPatchHierarchy& sph);
  std::vector<RayBundle> bundles_;  // by SPH index
};

}  // namespace oqbench::oq
