#pragma once
// The query-pair hierarchy (QPH): a tree of pairs (BVH node, screen patch). Its root pairs the BVH
// root with the SPH root; a pair split in the BVH has 2 children (same patch, the node's two
// children), a pair split in the SPH up to 4 (same node, the patch's non-empty quarters); a leaf
// has none. Inner pairs are visible by construction; leaves carry the visibility found by their
// last occlusion query. Kept from frame to frame (temporal coherence). Pairs live in a pool with
// a free list, so merging and re-splitting reuse storage and indices stay stable.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace oqbench::oq {

// A hysteresis hold: each time it is extended it lasts twice as long as the last time (1, 2, 4,
// ... frames, up to a cap), from the frame after the extension.
struct Hold {
  std::int32_t length = 0;  // frames of the last extension
  std::int32_t until = -1;  // the hold is active before this frame
  bool active(std::int32_t frame) const { return frame < until; }
  void extend(std::int32_t frame, std::int32_t max_length) {
    length = std::min(std::max(1, 2 * length), max_length);
    until = frame + 1 + length;
  }
};

struct QueryPair {
  std::int32_t node = -1;            // BVH node index
  std::int32_t patch = -1;           // SPH index
  std::int32_t depth = 0;            // depth in the QPH (root = 0)
  bool visible = false;              // leaves: result of the last query; inner pairs: true
  std::int32_t rendered_frame = -1;  // frame it was last rendered in
  std::int32_t queried_frame = -1;   // frame it was last queried in (-1: never)
  std::int32_t query = -1;           // pending occlusion query (slot), -1 if none
  std::int32_t merged_frame = -1;    // frame step 1 last merged its children away (-1: never)
  Hold merge_hold;                   // step 1 keeps its children while active (merge hysteresis)
  std::int32_t demoted_frame = -1;   // frame it was last demoted after (visible without a hit of its own)
  Hold demote_hold;                  // not demoted while active (it came back at once after a demotion)
  std::int32_t parent = -1;
  std::array<std::int32_t, 4> children{-1, -1, -1, -1};
  std::int32_t child_count = 0;

  bool leaf() const { return child_count == 0; }
};

class QueryPairHierarchy {
 public:
  // A hierarchy holding only the root pair (invisible: it has not been queried yet).
  QueryPairHierarchy(std::int32_t bvh_root = 0, std::int32_t sph_root = 0);

  // Back to the single invisible root pair (temporal coherence off, or a new scene).
  void reset(std::int32_t bvh_root = 0, std::int32_t sph_root = 0);

  static constexpr std::int32_t root() { return 0; }
  QueryPair& pair(std::int32_t i) { return pool_[std::size_t(i)]; }
  const QueryPair& pair(std::int32_t i) const { return pool_[std::size_t(i)]; }

  // Adds an invisible leaf child (node, patch) to `parent`; at most 4 children.
  std::int32_t add_child(std::int32_t parent, std::int32_t node, std::int32_t patch);
  // Deletes the whole subtree below `parent` (it becomes a leaf; its own flags are unchanged).
  void remove_children(std::int32_t parent);

  std::size_t pair_count() const { return live_; }  // pairs in the tree
  std::size_t leaf_count() const;                   // O(pairs)
  std::size_t capacity() const { return pool_.size(); }

  // Leaves in depth-first order from the root (children in index order).
  std::vector<std::int32_t> leaves() const;

 private:
  std::int32_t allocate();
  std::vector<QueryPair> pool_;
  std::vector<std::int32_t> free_;
  std::size_t live_ = 0;
};

}  // namespace oqbench::oq
