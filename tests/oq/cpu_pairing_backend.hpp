#pragma once
// A test double of the GL passes: a PairingBackend that answers occlusion queries and renders
// pairs on the CPU in double precision, so the four steps of the pairing can be checked without a
// GL context (closest hit with the depth-test culling of the GL query pass, or any hit). It also
// checks the batching contract: a query's result is only asked for after a flush.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/oq/pairing/pairing.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace oqbench::oq::test {

// Möller-Trumbore in double; t strictly inside (tnear, tfar); degenerate triangles never hit.
inline bool cpu_triangle_hit(const Scene& scene, std::uint32_t tri, const Ray& r, double tfar, double& t, double& u,
                             double& v) {
  const glm::dvec3 a(scene.corner(tri, 0)), b(scene.corner(tri, 1)), c(scene.corner(tri, 2));
  const glm::dvec3 o(r.org), d(r.dir);
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const glm::dvec3 s = o - a;
  u = glm::dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  v = glm::dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  t = glm::dot(e2, q) * inv;
  return t > double(r.tnear) && t < tfar;
}

// Entry distance of the ray into the closed box, or +inf on a miss (zero direction components:
// the slab is all or nothing).
inline double cpu_box_entry(const BvhNode& n, const Ray& r) {
  double t0 = double(r.tnear), t1 = double(r.tfar);
  for (int a = 0; a < 3; ++a) {
    const double o = r.org[a], d = r.dir[a], lo = n.lo[a], hi = n.hi[a];
    if (d == 0.0) {
      if (o < lo || o > hi) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (lo - o) / d, tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

class CpuPairingBackend : public PairingBackend {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  CpuPairingBackend(const Scene& scene, const Bvh& bvh, const ScreenPatchHierarchy& sph, bool any_hit)
      : scene_(scene), bvh_(bvh), sph_(sph), any_hit_(any_hit) {}

  void set_rays(std::vector<Ray> rays) {
    rays_ = std::move(rays);
    best_t_.assign(rays_.size(), std::numeric_limits<double>::infinity());
    prim_.assign(rays_.size(), kNoHit);
  }
  static std::vector<Ray> camera_rays(const PinholeCamera& cam) {
    std::vector<Ray> rays;
    for (int y = 0; y < cam.height(); ++y)
      for (int x = 0; x < cam.width(); ++x) {
        Ray r;
        r.org = cam.origin();
        r.dir = cam.direction(x, y);
        rays.push_back(r);
      }
    return rays;
  }

  void render_pairs(std::span<const PairRef> pairs) override {
    for (const PairRef& p : pairs) {
      rendered_patches.push_back(p.patch);
      const BvhNode& n = bvh_.node(std::size_t(p.node));
      const ScreenPatch& patch = sph_.patch(std::size_t(p.patch));
      for (int y = patch.y0; y < patch.y1; ++y)
        for (int x = patch.x0; x < patch.x1; ++x) {
          const std::size_t i = std::size_t(y) * std::size_t(sph_.width()) + std::size_t(x);
          const Ray& r = rays_[i];
          if (!r.active()) continue;
          for (std::uint32_t k = n.first; k <= n.last; ++k) {
            const std::uint32_t tri = bvh_.triangle_indices()[k];
            ++tri_tests;
            double t, u, v;
            const double limit = any_hit_ ? double(r.tfar) : std::min(double(r.tfar), best_t_[i]);
            if (!cpu_triangle_hit(scene_, tri, r, limit, t, u, v)) continue;
            best_t_[i] = any_hit_ ? 0.0 : t;
            prim_[i] = tri;
          }
        }
    }
    rendered += pairs.size();
  }
  void issue_query(std::int32_t slot, const PairRef& pair) override {
    if (std::size_t(slot) >= pending_.size()) pending_.resize(std::size_t(slot) + 1);
    queried_patches.push_back(pair.patch);
    const BvhNode& n = bvh_.node(std::size_t(pair.node));
    const ScreenPatch& patch = sph_.patch(std::size_t(pair.patch));
    std::uint64_t samples = 0;
    for (int y = patch.y0; y < patch.y1; ++y)
      for (int x = patch.x0; x < patch.x1; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(sph_.width()) + std::size_t(x);
        if (!rays_[i].active()) continue;
        ++box_tests;
        // The GL pass: depth test LEQUAL of the box entry against the current hit, so that a hit
        // on the box's own face keeps its pair visible (any hit: occluded rays never pass).
        const double entry = cpu_box_entry(n, rays_[i]);
        if (entry < kInf && (any_hit_ ? best_t_[i] > 0.0 : entry <= best_t_[i])) ++samples;
      }
    pending_[std::size_t(slot)] = Pending{samples, false, true};
  }
  // With an eye (every ray starts there): the eye's distance to the box, as GlPairPasses gives for
  // camera rays; else 0 (no order).
  void set_eye(std::optional<glm::dvec3> eye) { eye_ = eye; }
  float near_distance(const PairRef& pair) const override {
    if (!eye_) return 0.f;
    const BvhNode& n = bvh_.node(std::size_t(pair.node));
    const glm::dvec3 d = glm::max(glm::max(glm::dvec3(n.lo) - *eye_, *eye_ - glm::dvec3(n.hi)), glm::dvec3(0.0));
    return float(std::sqrt(glm::dot(d, d)));
  }
  void flush_queries() override {
    for (Pending& p : pending_) p.flushed = p.flushed || p.live;
    ++flushes;
  }
  bool query_ready(std::int32_t slot) override {
    // Simulated latency: a result becomes ready on the second look after its flush.
    Pending& p = pending_[std::size_t(slot)];
    if (!p.flushed) return false;
    return p.looked++ > 0;
  }
  std::uint64_t query_samples(std::int32_t slot) override {
    Pending& p = pending_[std::size_t(slot)];
    EXPECT_TRUE(p.live) << "result of a slot that holds no query";
    EXPECT_TRUE(p.flushed) << "result asked for before its batch was flushed";
    p.live = false;
    return p.samples;
  }

  const std::vector<std::uint32_t>& prims() const { return prim_; }
  const std::vector<double>& best_t() const { return best_t_; }
  void clear_hits() { set_rays(rays_); }

  std::uint64_t tri_tests = 0, box_tests = 0, rendered = 0, flushes = 0;
  std::vector<std::int32_t> queried_patches, rendered_patches;  // every call's patch, in order

 private:
  struct Pending {
    std::uint64_t samples = 0;
    bool flushed = false;
    bool live = false;
    int looked = 0;
  };
  const Scene& scene_;
  const Bvh& bvh_;
  const ScreenPatchHierarchy& sph_;
  bool any_hit_;
  std::optional<glm::dvec3> eye_;
  std::vector<Ray> rays_;
  std::vector<double> best_t_;
  std::vector<std::uint32_t> prim_;
  std::vector<Pending> pending_;
};

// Brute force over all triangles (the same test), for comparison.
inline void brute_force(const Scene& scene, std::span<const Ray> rays, bool any_hit, std::vector<std::uint32_t>& prims,
                        std::vector<double>& ts) {
  prims.assign(rays.size(), kNoHit);
  ts.assign(rays.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!rays[i].active()) continue;
    for (std::uint32_t tri = 0; tri < scene.triangle_count(); ++tri) {
      double t, u, v;
      if (!cpu_triangle_hit(scene, tri, rays[i], std::min(double(rays[i].tfar), ts[i]), t, u, v)) continue;
      ts[i] = any_hit ? 0.0 : t;
      prims[i] = tri;
      if (any_hit) break;
    }
  }
}

}  // namespace oqbench::oq::test
