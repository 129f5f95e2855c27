#pragma once
// Counts the active rays inside a screen patch in O(1) (a summed-area table of the active mask),
// for the ray-box and ray-triangle test counters of the GL passes: every active pixel of a query
// rectangle performs exactly one slab test, every active pixel of a rendered pair one triangle
// test per triangle of the node (a pixel-aligned rectangle rasterizes exactly its pixels).
#include "renderer/core/ray_image.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <cstdint>
#include <vector>

namespace oqbench::oq {

// Active as the pair shaders see it: tfar >= tnear (false for NaN) and a non-zero direction.
bool ray_is_castable(const Ray& r);

class ActivePixelTable {
 public:
  void set_all_active(int width, int height);
  void set_from_rays(const RayImage& rays);

  std::uint64_t count(const ScreenPatch& p) const;
  // The active pixels of `p` at (x0 + k i, y0 + k j): the rays a query with query_stride k tests.
  std::uint64_t count_strided(const ScreenPatch& p, int k) const;
  std::uint64_t total() const;
  // True after set_all_active() (camera rays, or rays whose activity the CPU does not know).
  bool all_active() const { return all_active_; }

 private:
  int width_ = 0, height_ = 0;
  bool all_active_ = true;
  std::vector<std::uint32_t> sat_;  // (width + 1) x (height + 1), exclusive prefix sums
};

}  // namespace oqbench::oq
