#pragma once
// Helpers of the reference tests: running a caster on a camera or a ray image, and comparing the
// hits of two methods.
#include "reference/reference_casters.hpp"
#include "renderer/core/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace oqbench::test {

inline const std::vector<std::string>& embree_names() {
  static const std::vector<std::string> names = {"embree-single", "embree-packet4", "embree-packet8",
                                                 "embree-packet16"};
  return names;
}

inline std::unique_ptr<RayCaster> built(const std::string& name, const Scene& scene,
                                        const ReferenceOptions& options = {}) {
  auto caster = make_reference_caster(name, options);
  caster->build(scene);
  return caster;
}

inline std::vector<Hit> trace_primary(RayCaster& c, const PinholeCamera& cam, FrameStats* stats = nullptr) {
  std::vector<Hit> hits(std::size_t(cam.width()) * std::size_t(cam.height()), Hit{0.f, 12345u, 0.f, 0.f});
  FrameStats s;
  c.trace_primary(cam, hits, stats ? *stats : s);
  return hits;
}

inline std::vector<Hit> trace_closest(RayCaster& c, const RayImage& rays, FrameStats* stats = nullptr) {
  std::vector<Hit> hits(rays.rays.size(), Hit{0.f, 12345u, 0.f, 0.f});  // poisoned: every entry must be written
  FrameStats s;
  c.trace_closest(RaySet{RayType::reflection, 0}, rays, hits, stats ? *stats : s);
  return hits;
}

inline std::vector<std::uint8_t> trace_occluded(RayCaster& c, const RayImage& rays, FrameStats* stats = nullptr) {
  std::vector<std::uint8_t> occ(rays.rays.size(), 7);
  FrameStats s;
  c.trace_occluded(RaySet{RayType::shadow, 0}, rays, occ, stats ? *stats : s);
  return occ;
}

// Both hit the same point of the ray (|dt| <= 1e-6 t): a tie between coincident or duplicate
// triangles, or two triangles sharing the edge or vertex the ray passes through, where either
// triangle is a correct closest hit and which one a tracer reports depends on its traversal order.
inline bool same_point(const Hit& a, const Hit& b) {
  return a.hit() && b.hit() && std::abs(a.t - b.t) <= 1e-6f * std::max(a.t, b.t);
}

struct Agreement {
  std::size_t rays = 0;
  std::size_t same = 0;  // same triangle, or both miss
  std::size_t ties = 0;  // different triangles at the same point
  double strict() const { return rays ? double(same) / double(rays) : 1.0; }
  double with_ties() const { return rays ? double(same + ties) / double(rays) : 1.0; }
};

inline Agreement compare(const std::vector<Hit>& a, const std::vector<Hit>& b) {
  Agreement r;
  r.rays = a.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].prim == b[i].prim)
      ++r.same;
    else if (same_point(a[i], b[i]))
      ++r.ties;
  }
  return r;
}

}  // namespace oqbench::test
