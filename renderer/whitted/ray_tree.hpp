#pragma once
// The rays of one Whitted frame, flattened by ray type and bounce level so that every method can
// be handed (and timed on) exactly the same rays, one RayCaster call per (ray type, bounce).
// Bounce levels follow RaySet (renderer/core/ray_set.hpp): a ray's bounce is the level of the
// hits it starts from (0 = the primary hits); the camera's rays are bounce 0 too.
//
//   hit level 0: primary rays (bounce 0) -> shadow, reflection, refraction rays of bounce 0
//   hit level k: reflection/refraction rays of bounce k-1 hit -> shadow, reflection, refraction
//                rays of bounce k (reflection/refraction only while k < max_depth)
//
// A pixel may own several rays of one type and bounce (a glass sphere in a mirror: the
// reflection of the refracted ray and of the reflected one), so a set holds `layers` screens of
// width x height stacked vertically: ray i belongs to pixel i % (width * height), and each layer
// keeps the screen's layout (coherent for packet tracers and for screen-patch methods; layer 0
// holds every pixel's first ray). Every (type, bounce) the plan runs is present in every frame,
// with at least one layer (possibly no active ray), so CSV rows stay the same from frame to frame.
// After them come the ao and diffuse sets (renderer/whitted/sampled_sets.hpp): one per sample
// index, of one layer, bounce 0, from the primary hits.
#include "renderer/core/frame_stats.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/ray_set.hpp"
#include "renderer/core/ray_type.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace oqbench {

struct RayTreeSet {
  RayType type = RayType::primary;
  int bounce = 0;
  bool camera = false;            // the primary set of a camera: cast with trace_primary
  int layers = 1;                 // rays.height == height * layers
  RayImage rays;                  // primary: the camera's rays (methods generate their own)
  std::vector<glm::vec3> weight;  // closest-hit sets: each ray's throughput (0 when inactive)
  int shadow_set = -1;            // Whitted closest-hit sets: the set holding the shadow rays of their
  std::size_t shadow_offset = 0;  //   hits, and where in it their ray 0 is (-1: no shadow rays)
  std::size_t active = 0;         // active rays

  int sample = 0;  // ao and diffuse sets: the sample index (RaySet::sample)

  bool occlusion() const { return is_any_hit(type); }  // shadow and ao: cast with trace_occluded
  // ao and diffuse sets: rays sampled from the primary hits (sampled_sets.hpp), which shade nothing
  // in the Whitted image and start no further rays.
  bool sampled() const { return is_sampled(type); }
  RaySet ray_set() const { return {type, bounce, sample}; }  // what each cast names
  // Level of the hits these rays find (closest-hit sets): 0 for primary rays, bounce + 1 for
  // reflection and refraction rays.
  int hit_level() const { return type == RayType::primary ? 0 : bounce + 1; }
};

struct RayTree {
  int width = 0, height = 0;
  std::vector<RayTreeSet> sets;  // in casting order (a set depends only on earlier ones)

  std::size_t pixels() const { return std::size_t(width) * std::size_t(height); }
  // Index of the set of (type, bounce), or nullopt.
  std::optional<std::size_t> find(RayType type, int bounce) const;
  int max_bounce() const;
};

// One method's answers for the sets of a tree (same indices): hits for primary / closest-hit sets,
// occlusion (1 = occluded) for shadow sets; the other vector of a set stays empty.
struct RayTreeResults {
  std::vector<std::vector<Hit>> hits;
  std::vector<std::vector<std::uint8_t>> occluded;

  // Makes room for every set of `tree` (existing answers are kept).
  void resize_for(const RayTree& tree);
};

// Casts set `index` of `tree` with `caster` into `results` (trace_primary with `camera` for the
// primary set, trace_closest for reflection/refraction, trace_occluded for shadow sets).
void trace_set(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree, std::size_t index,
               RayTreeResults& results, FrameStats& stats);

// Rays of set `index` that hit (closest-hit sets) or are occluded (shadow sets), active ones only.
std::uint64_t set_hits(const RayTree& tree, std::size_t index, const RayTreeResults& r);
// Fraction of the set's active rays on which `a` and `b` agree (same triangle or both missing; same
// occlusion); 1 when no ray is active.
double set_agreement(const RayTree& tree, std::size_t index, const RayTreeResults& a, const RayTreeResults& b);

}  // namespace oqbench
