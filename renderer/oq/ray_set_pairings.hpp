#pragma once
// The OQ method's ray sets and their pairings, kept across frames: one CastSet (its own SPH, GL
// pair passes and Pairing, i.e. its query-pair hierarchy) per RaySetKey, created on first use,
// and the four pairing steps that cast a set (Pairing: merge, render the previously visible
// pairs, recursive pairing, render the newly visible ones). Both the OQ method's ray casts
// (OqMethod) and its frame path (OqFramePath) cast through this interface, and only through it.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/frame_stats.hpp"
#include "renderer/gl/pass_clock.hpp"
#include "renderer/oq/cast_time.hpp"
#include "renderer/oq/oq_params.hpp"
#include "renderer/oq/pairing/pairing.hpp"
#include "renderer/oq/pairing/patch_ray_bounds.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"
#include "renderer/oq/passes/gpu_scene.hpp"
#include "renderer/oq/passes/pair_passes.hpp"
#include "renderer/oq/passes/pair_programs.hpp"
#include "renderer/oq/ray_set.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

namespace oqbench::oq {

// One ray set's state across frames.
struct CastSet {
  RaySetKey key;
  std::unique_ptr<ScreenPatchHierarchy> sph;  // over the set's ray image (width x height)
  std::unique_ptr<GlPairPasses> passes;       // its query and render passes, hit target, counters
  std::unique_ptr<Pairing> pairing;           // its QPH and the four steps
  int frames = 0;                             // casts since created (or its resolution changed)
  std::size_t live_patches = 0;               // patches with a live ray in its last cast
  PatchRayBounds bounds;                      // its rays' bounds per patch, when culling ([oq] cull_pairs)
};

class RaySetPairings {
 public:
  // Every reference outlives the sets (OqMethod owns them all; the GL context is current).
  RaySetPairings(const OqParams& params, const Bvh& bvh, const OqGpuScene& gpu, PairPrograms& programs,
                 PassClock& clock);

  // The set of `key` at width x height: created, or rebuilt from the roots when its resolution
  // changed (e.g. a bounce with more layers of rays). References stay valid as sets are added.
  CastSet& ensure(const RaySetKey& key, int width, int height);
  // The set's live patches for its next cast (empty: every patch live).
  void set_live_patches(CastSet& s, std::vector<std::uint8_t> live);
  // The bounds of the set's rays for its next cast: its pairing culls pairs no ray can reach.
  void set_patch_bounds(CastSet& s, PatchRayBounds bounds);
  // The four steps on the set's current rays (merge timed on the CPU clock, the others by clock()).
  void cast(CastSet& s);
  // After the hits were read ([oq] demote_stale_leaves): visible leaves without a hit become
  // invisible (Pairing::demote_leaves_without_hits); CPU time, counted with the merge.
  void demote_stale_leaves(CastSet& s);

  // Into `stats`: the pass times since the last report (merge included) and cast_ms by the rule of
  // `row` (renderer/oq/cast_time.hpp: the four pairing steps of a cast of rays, or a whole frame).
  void report_times(FrameStats& stats, CastRow row);
  // Into `stats`: one set's counters of its last cast; test_counters adds box_tests / tri_tests
  // (exact with GPU counters or rays known on the CPU, else CPU upper bounds).
  void add_counters(CastSet& s, FrameStats& stats, bool test_counters);

  const CastSet* find(const RaySetKey& key) const;
  const CastSet* last() const { return last_; }
  // Every set so far, in key order.
  std::vector<RaySetInfo> infos() const;
  // Forgets every set's QPH (the next frame of each starts from the roots).
  void reset_pairing();
  PassClock& clock() { return clock_; }

 private:
  const OqParams& params_;
  const Bvh& bvh_;
  const OqGpuScene& gpu_;
  PairPrograms& programs_;
  PassClock& clock_;
  std::map<RaySetKey, CastSet> sets_;  // node-based: references stay valid as sets are added
  CastSet* last_ = nullptr;
  double merge_ms_ = 0.0;                       // step 1 of the casts since the last report (CPU clock)
  std::vector<std::int32_t> leaf_of_triangle_;  // Bvh::leaf_of_triangle(), made by the first demotion
};

}  // namespace oqbench::oq
