#pragma once
// Batched queries (OqParams::batched_queries, the thesis's future work): instead of one
// occlusion query per (node, patch) pair, every pair of a flushed batch is drawn in one instanced
// draw, and the query shader counts the samples that pass its depth test (done in the shader,
// against the depth snapshot, which equals the depth buffer during step 3) into this batch's
// SSBO, one counter per pair. A fence marks when the batch is done; its counters are read back
// once, with the first result asked for. The counts are those an occlusion query would give
// (GL_SAMPLES_PASSED, one sample a pixel), so the pairing's decisions are the same.
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gl_buffer.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace oqbench::oq {

class BatchedQueries {
 public:
  BatchedQueries() = default;
  ~BatchedQueries();
  BatchedQueries(const BatchedQueries&) = delete;
  BatchedQueries& operator=(const BatchedQueries&) = delete;

  // A new batch whose position i is the result of slots[i]; returns its zeroed counter buffer
  // (bind it as the query shader's PairSamples SSBO before the draw).
  const GlBuffer& begin(std::span<const std::int32_t> slots);
  // After the batch's draw: a barrier for the shader's writes and a fence.
  void end();
  // Whether the result of `slot` can be read without waiting; the result (waits for the fence).
  bool ready(std::int32_t slot) const;
  std::uint64_t samples(std::int32_t slot);

 private:
  struct Batch {
    GlBuffer counters;
    GLsync fence = nullptr;
    std::vector<std::uint32_t> values;  // read back with the first result asked for
    bool read = false;
    std::size_t unread = 0;  // results not yet asked for; 0: free for a new batch
  };
  void retire(Batch& b);

  std::vector<Batch> batches_;
  std::vector<std::pair<std::int32_t, std::int32_t>> where_;  // slot -> (batch, position)
  std::int32_t open_ = -1;                                    // the batch begun and not ended
};

}  // namespace oqbench::oq
