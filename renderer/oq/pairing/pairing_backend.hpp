#pragma once
// The renderer's side of the pairing (renderer/oq/pairing/pairing.hpp): PairingBackend, implemented on
// GL by GlPairPasses (renderer/oq/passes/pair_passes.hpp) and on the CPU by the tests' brute force
// (tests/oq/cpu_pairing_backend.hpp), so the pairing's logic is testable without a GL context.
#include <cstdint>
#include <span>

namespace oqbench::oq {

// A (BVH node, screen patch) pair as the backend sees it.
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

}  // namespace oqbench::oq
