#pragma once
// The pairing of BVH nodes with screen patches by occlusion queries: the four steps of the method
// (thesis 4.3.4), run once per frame and ray type on a QueryPairHierarchy kept across frames.
//
//   1. merge_previously_invisible_pairs()  inner pairs whose children are all invisible leaves lose
//                                          their children and become (invisible) leaves, bottom-up
//   2. render_previously_visible_pairs()   renders every visible QPH leaf and fills TraversalQueue
//                                          with all leaves, visible and invisible
//   3. recursive_pairing()                 the loop over TraversalQueue and QueryQueue: queries the
//                                          invisible leaves (visible ones with probability
//                                          requery_probability), in batches; results are read only
//                                          after a batch is issued; visible non-terminal pairs are
//                                          split and their children queued; newly visible terminal
//                                          pairs are collected
//   4. render_newly_visible_pairs()        renders the pairs found in step 3
//
// Only live rays take part: with set_live_patches(), a pair whose patch holds no live (castable)
// ray is never queried nor rendered in steps 2 and 3; it becomes an invisible leaf without a query
// (counted in pairs_skipped), so step 1 of the next frame merges what died with it.
//
// Culling (set_patch_bounds(), exact): a pair whose node box no live ray of its patch can meet
// (PatchRayBounds) is invisible without a query in step 3, and a visible leaf of such a pair is
// neither rendered nor queried in step 2 (it becomes invisible: the rays moved away from it). Both
// count in pairs_culled. A query of such a pair would pass no sample and rendering it would give no
// hit, so the hits are those of the unculled method.
//
// The GL work goes through PairingBackend, so the logic is testable without a GL context.
#include "renderer/bvh/bvh.hpp"
#include "renderer/oq/pairing/pairing_backend.hpp"
#include "renderer/oq/pairing/pairing_counters.hpp"
#include "renderer/oq/pairing/pairing_options.hpp"
#include "renderer/oq/pairing/patch_ray_bounds.hpp"
#include "renderer/oq/pairing/query_pair_hierarchy.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"
#include "renderer/oq/pairing/split_criterion.hpp"
#include "renderer/oq/pairing/traversal_queue.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace oqbench::oq {

class Pairing {
 public:
  // `nodes` (the BVH, may be empty: nothing is ever rendered) and `sph` must outlive the pairing.
  Pairing(std::span<const BvhNode> nodes, const ScreenPatchHierarchy& sph, const PairingOptions& options);

  // Starts a frame: zeroes the counters, and rebuilds the QPH from the roots when
  // `temporal_coherence` is false.
  void begin_frame(bool temporal_coherence);
  void reset();  // forgets the QPH (next frame starts from the roots)

  // Which SPH patches hold at least one live ray (by SPH index, sph.size() entries, nonzero =
  // live); an empty vector means every patch is live (e.g. camera rays). Kept until replaced.
  // Throws std::invalid_argument for a size other than 0 or sph.size().
  void set_live_patches(std::vector<std::uint8_t> live);
  bool patch_live(std::int32_t patch) const { return live_.empty() || live_[std::size_t(patch)] != 0; }
  // Bounds of every patch's live rays for culling (nullptr: no culling). Kept until replaced; it
  // must stay alive and match the rays of every frame cast while it is set.
  void set_patch_bounds(const PatchRayBounds* bounds) { bounds_ = bounds; }
  // Whether no live ray of the pair's patch can meet its node's box (false without bounds).
  bool culled(const QueryPair& q) const;

  // The four steps, in this order, once per frame.
  void merge_previously_invisible_pairs();
  void render_previously_visible_pairs(PairingBackend& backend);
  void recursive_pairing(PairingBackend& backend);
  void render_newly_visible_pairs(PairingBackend& backend);

  // After the frame's hits are known (exact lever, [oq] demote_stale_leaves): every visible leaf
  // whose node holds the hit of no pixel of its patch becomes invisible (leaves_demoted). It is
  // queried in the next frame's step 3 and rendered there in step 4 if it is still visible, so no
  // hit is lost; a leaf that only stays visible because nothing re-queries it (after a camera cut,
  // or the first frame, which queries with no hits rendered yet) stops being rendered. A leaf
  // that is visible again in the very next frame (its box lies in front of hits its triangles
  // never win) is not demoted again for 1, 2, 4, ... up to 32 frames.
  // `ids`: the triangle id per pixel (kNoHit: none), `leaf_of_triangle`: the BVH leaf of each id.
  void demote_leaves_without_hits(std::span<const std::uint32_t> ids, std::span<const std::int32_t> leaf_of_triangle);

  // All four steps (tests; the OQ method times each step itself).
  void run_frame(PairingBackend& backend, bool temporal_coherence);

  const QueryPairHierarchy& qph() const { return qph_; }
  const PairingCounters& counters() const { return counters_; }
  const PairingOptions& options() const { return options_; }
  int frame() const { return frame_; }
  bool terminal(const QueryPair& q) const;

 private:
  // A query's result, or (queried = false) a visibility known without one.
  void handle_result(std::int32_t id, bool visible, bool queried = true);
  void split(std::int32_t id, SplitChoice choice);
  void queue_child(std::int32_t id);
  // A pair that culled() found invisible: an invisible leaf, counted in pairs_culled.
  void mark_culled(QueryPair& q);
  std::int32_t acquire_slot();
  // Step 3's query loop over `queue` (TraversalQueue itself, or a wave taken from it); split
  // children always go into TraversalQueue.
  void query_pairs(PairingBackend& backend, TraversalQueue& queue);
  // The next wave: the query_wave pairs of TraversalQueue nearest the rays, nearest first.
  void take_wave(const PairingBackend& backend);
  // PairingBackend::near_distance of a pair, asked once per pair and frame (every wave sorts the
  // whole of TraversalQueue by it).
  float near_of(const PairingBackend& backend, std::int32_t id);
  bool requery_now();
  // Whether an invisible leaf waits for a later frame (invisible_requery_interval).
  bool defer_invisible(const QueryPair& q) const;

  std::span<const BvhNode> nodes_;
  const ScreenPatchHierarchy* sph_;
  PairingOptions options_;
  float root_area_ = 0.f;
  QueryPairHierarchy qph_;
  int frame_ = -1;
  PairingCounters counters_;
  TraversalQueue traversal_queue_;
  QueryQueue query_queue_;
  TraversalQueue wave_;
  struct NearCache {
    int frame = -1;
    std::int32_t node = -1, patch = -1;
    float near = 0.f;
  };
  std::vector<NearCache> near_cache_;  // by pair id (near_of)
  std::vector<std::int32_t> newly_visible_;
  std::vector<std::int32_t> free_slots_;
  std::int32_t slot_count_ = 0;
  std::vector<PairRef> render_list_;
  std::mt19937_64 rng_;
  std::vector<std::uint8_t> live_;  // by SPH index; empty: all live
  const PatchRayBounds* bounds_ = nullptr;
};

}  // namespace oqbench::oq
