#pragma once
// Helpers of the OQ method's GL tests: running `oq` and `truth` on the same rays and comparing.
#include "reference/reference_casters.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/oq/oq_method.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace oq::test {

struct Agreement {
  std::size_t rays = 0;    // compared rays (active ones for secondary rays)
  std::size_t agree = 0;   // same triangle (or same occlusion)
  std::size_t ties = 0;    // different triangles hit at the same distance (coplanar overlapping or
                           // duplicate triangles, or a shared edge): either answer is right
  std::size_t t_off = 0;   // same triangle but t off by more than 1e-4 relative
  double fraction() const { return rays ? double(agree) / double(rays) : 1.0; }
  double fraction_with_ties() const { return rays ? double(agree + ties) / double(rays) : 1.0; }
};

inline Agreement compare_hits(std::span<const Hit> oq, std::span<const Hit> truth) {
  Agreement g;
  for (std::size_t i = 0; i < oq.size(); ++i) {
    ++g.rays;
    const Hit& a = oq[i];
    const Hit& b = truth[i];
    if (a.prim == b.prim) {
      ++g.agree;
      if (a.hit() && std::abs(a.t - b.t) > 1e-4f * std::max(1.f, std::abs(b.t))) ++g.t_off;
    } else if (a.hit() && b.hit() && std::abs(a.t - b.t) <= 1e-5f * std::max(1.f, b.t)) {
      ++g.ties;
    }
  }
  return g;
}

inline Agreement compare_occlusion(const RayImage& rays, std::span<const std::uint8_t> a,
                                   std::span<const std::uint8_t> b) {
  Agreement g;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rays.rays[i].active()) {
      EXPECT_EQ(a[i], 0) << "an inactive ray was reported occluded at " << i;
      continue;
    }
    ++g.rays;
    g.agree += a[i] == b[i];
  }
  return g;
}

// Small leaves and patches, and a debug context: a GL error aborts in the call that caused it.
inline OqParams test_params() {
  OqParams p;
  p.gl_debug = true;
  return p;
}
inline OqParams small_params() {
  OqParams p = test_params();
  p.max_leaf_triangles = 4;
  p.sph_depth = 3;
  return p;
}

// A truth caster for `scene` (built).
inline std::unique_ptr<RayCaster> truth_for(const Scene& scene) {
  auto t = make_reference_caster("truth");
  t->build(scene);
  return t;
}

}  // namespace oq::test
