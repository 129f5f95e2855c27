#pragma once
// The pairing's parameters (Pairing's constructor; OqParams::pairing holds the OQ method's, from the
// [oq] keys of the same names).
#include "renderer/oq/pairing/split_criterion.hpp"

#include <cstdint>

namespace oqbench::oq {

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

}  // namespace oqbench::oq
