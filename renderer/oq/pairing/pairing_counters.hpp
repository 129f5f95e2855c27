#pragma once
// What the pairing counts per frame (Pairing::counters(), zeroed by begin_frame()); the OQ method
// adds them to FrameStats (RaySetPairings::add_counters) and reports each ray set's last ones.
#include <cstdint>

namespace oqbench::oq {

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

}  // namespace oqbench::oq
