#pragma once
// "truth": the ground truth every method is validated against, independent of Embree. Single rays
// in double precision (primary rays from PinholeCamera::direction_d), the watertight ray/triangle
// test of Woop et al. 2013 and a conservative double-precision slab test (watertight.hpp), over
// the project's own binned-SAH Bvh. Traversal is front to back (the nearer child first, the
// farther one pushed with its entry distance and skipped when that lies beyond the closest hit);
// occlusion stops at the first hit in (tnear, tfar). Degenerate triangles (is_degenerate) are
// never hit. TBB-parallel over 16x16 tiles, in IEEE mode (no FTZ/DAZ).
//
// Counters per call (FrameStats::add): "box_tests" (ray-box tests: the root plus both children of
// every inner node visited) and "tri_tests" (ray-triangle tests: every triangle of every leaf
// visited), the per-ray traversal work the OQ method's counters are compared with.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray_caster.hpp"

#include <glm/glm.hpp>

namespace oqbench {

class TruthCaster final : public RayCaster {
 public:
  explicit TruthCaster(const BvhBuildParams& params = {});

  std::string name() const override { return "truth"; }
  void build(const Scene& scene) override;
  // The Bvh's build_info() (bvh_nodes, bvh_sah_cost, ...) plus truth_build_ms.
  std::map<std::string, double> build_info() const override;

  void trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) override;
  void trace_closest(RaySet set, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) override;
  void trace_occluded(RaySet set, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) override;

  const Bvh& bvh() const { return bvh_; }

  // Per-ray work of one traversal.
  struct Work {
    std::uint64_t box_tests = 0;
    std::uint64_t tri_tests = 0;
  };
  // One ray in double precision over (tmin, tmax); a miss gives Hit{}. For tests and tools.
  Hit closest(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Work& work) const;
  bool occluded(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Work& work) const;

 private:
  // A triangle in traversal order (slot k of the Bvh), corners widened to double once.
  struct Triangle {
    glm::dvec3 a, b, c;
    std::uint32_t prim;
    bool degenerate;
  };
  struct StackEntry {
    std::int32_t node;
    double t_entry;
  };

  template <bool AnyHit>
  bool traverse(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Hit& hit, Work& work,
                StackEntry* stack) const;
  std::size_t stack_size() const { return std::size_t(bvh_.max_depth()) + 2; }
  // One ray, with a stack of its own (closest, occluded).
  template <bool AnyHit>
  bool trace_one(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Hit& hit, Work& work) const;
  // One ray per pixel of a width x height image, tiles in parallel, timed into stats.cast_ms:
  // ray_of(x, y, ray) sets the pixel's ray (a PixelRay, truth_caster.cpp; false: none to cast),
  // store(pixel, found, hit) keeps
  // the result (pixel = y * width + x).
  template <bool AnyHit, typename RayOf, typename Store>
  void cast_pixels(int width, int height, FrameStats& stats, const RayOf& ray_of, const Store& store) const;

  BvhBuildParams params_;
  Bvh bvh_;
  std::vector<Triangle> triangles_;
  double build_ms_ = 0.0;
  bool built_ = false;
};

}  // namespace oqbench
