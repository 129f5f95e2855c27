#pragma once
// The bare Embree loop: `oqbench embree-loop`, a benchmark of its own that casts a config's primary
// rays with nothing of the harness around it, so that the harness's embree-packet16 can be held
// against what Embree reaches by itself (`oqtools embree-overhead` runs the two in turn).
//
// This is the harness (config, camera path, timing); the loop that casts, with the same rays, tiles
// and flags as embree-packet16, is its kernel in reference/embree_loop_kernel.hpp. Each frame is
// cast back to back with nothing in between.
#include "bench/config.hpp"

#include <cstdint>
#include <vector>

namespace oqbench {

struct EmbreeLoopResult {
  int width = 0, height = 0;
  std::vector<double> frame_ms;           // the cast time of each frame (the parallel loop only)
  std::vector<std::uint64_t> frame_hits;  // rays that hit something, per frame (a check on the rays)
  std::uint64_t rays_per_frame = 0;
};

// Casts frames 0..frames-1 of the config's camera path (all of them when frames <= 0), each
// `repeat` times in a row, sleeping `idle_ms` before each cast (0: none; a harness's gap between
// casts, in which TBB's workers fall asleep). Throws InputError for a bad config.
EmbreeLoopResult run_embree_loop(const BenchConfig& config, int frames, int repeat, double idle_ms = 0.0);

}  // namespace oqbench
