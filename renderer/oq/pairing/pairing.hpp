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
#include "renderer/oq/pairing/patch_ray_bounds.hpp"
#include "renderer/oq/pairing/query_pair_hierarchy.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"
#include "renderer/oq/pairing/split_criterion.hpp"

#include <cstdint>
#include <deque>
#include <random>
#include <span>
#include <vector>

namespace oqbench::oq {

struct PairRef {
  std::int32_t node = 0;   // BVH node
  std::int32_t patch = 0;  // SPH index
};

// What the pairing asks of the renderer. Queries are identified by small integer slots that the
// pairing reuses once their result is read. A backend may defer the work of issue_query() until
// flush_queries(); the pairing asks for a result only after the flush that follows its issue.
class PairingBackend {
 public:
  virtual ~PairingBackend() = default;
  // Casts the rays of each pair's patch against the triangles of its node.
  virtual void render_pairs(std::span<const PairRef> pairs) = 0;
  // Starts an occlusion query in `slot` that counts the patch's rays hitting the node's box.
  virtual void issue_query(std::int32_t slot, const PairRef& pair) = 0;
  // Called after each batch of issued queries (e.g. glFlush).
  virtual void flush_queries() = 0;
  // A lower bound of the distance along any ray of the pair's patch to the node's box (the order
  // of step 3's waves, nearest first); 0 where none is known.
  virtual float near_distance(const PairRef& pair) const {
    (void)pair;
    return 0.f;
  }
  // Whether a query of the pair would certainly pass a sample now: a ray of its patch surely meets
  // the box where nothing has been rendered yet this frame (step 3 then takes it as visible
  // without a query). false where the backend cannot tell.
  virtual bool certainly_visible(const PairRef& pair) const {
    (void)pair;
    return false;
  }
  // Whether the result of `slot` can be read without waiting.
  virtual bool query_ready(std::int32_t slot) = 0;
  // The number of samples that passed in `slot` (waits for the result).
  virtual std::uint64_t query_samples(std::int32_t slot) = 0;
};

struct PairingOptions {
  SplitCriterion split = SplitCriterion::RelativeArea;
  double requery_probability = 0.1;  // visible leaves re-queried per frame with this probability
  int query_batch = 64;              // queries issued before results are read (>= 1)
  std::uint64_t seed = 1;            // of the re-query random choice (deterministic)
  // Approximations (the defaults are exact):
  // a query that passes at most this many samples counts as invisible (CHC++'s approximate
  // visibility); 0: any sample makes a pair visible.
  std::uint64_t visibility_threshold = 0;
  // Invisible leaves that were queried before are re-queried only every k-th frame, staggered by
  // (node, patch) so each frame re-queries about 1/k of them; in between they stay invisible and
  // unrendered, so what became visible there is missed until their turn. 1: every frame.
  int invisible_requery_interval = 1;
  // Merge hysteresis (exact): a pair that step 1 merges and step 3 splits again in the same frame
  // (visible while all its children are invisible: churn) keeps its children in step 1 for the
  // next 1, 2, 4, ... up to max_merge_hold frames. 0: merge whenever the children are invisible.
  int max_merge_hold = 32;
  // Step 3 in waves (exact): the query_wave pairs of TraversalQueue nearest the rays
  // (PairingBackend::near_distance; queue order among equals) are queried, their results handled,
  // and the leaves they found visible rendered at once, before the next wave is chosen from what
  // is left and their children; so later queries meet the hits of nearer leaves. Deterministic: a
  // wave's results are all read before the next. 0: the thesis's step 3 (queries stream, every
  // newly visible leaf is rendered in step 4).
  int query_wave = 0;
};

// Per-frame counters of the pairing (zeroed by begin_frame()).
struct PairingCounters {
  std::uint64_t queries = 0;             // occlusion queries issued
  std::uint64_t queries_visible = 0;     // of those, with samples passed > 0
  std::uint64_t queries_certain = 0;     // pairs taken as visible without a query (certainly_visible)
  std::uint64_t requeries = 0;           // queries of visible leaves (part of `queries`)
  std::uint64_t pairs_rendered = 0;      // pairs rendered in steps 2 and 4
  std::uint64_t pairs_rendered_new = 0;  // of those, in step 4
  std::uint64_t splits = 0;              // pairs split in step 3
  std::uint64_t merges = 0;              // pairs that lost their children in step 1
  std::uint64_t merges_held = 0;         // merges step 1 left out (merge hysteresis)
  std::uint64_t leaves_demoted = 0;      // visible leaves made invisible: no hit of theirs (demote_leaves_without_hits)
  std::uint64_t pairs_skipped = 0;       // leaves left unqueried and unrendered: no live ray in the patch
  std::uint64_t queries_deferred = 0;    // invisible leaves not re-queried this frame (invisible_requery_interval)
  std::uint64_t pairs_culled = 0;        // pairs found invisible on the CPU (PatchRayBounds), not by a query
  double query_wait_ms = 0.0;            // CPU time blocked in query_samples() on unready results
};

// The two queues of step 3 (thesis names): QPH leaves still to process, and pairs whose query was
// issued but not yet read.
using TraversalQueue = std::deque<std::int32_t>;
using QueryQueue = std::deque<std::int32_t>;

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
