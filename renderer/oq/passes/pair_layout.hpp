#pragma once
// The pair passes' GPU layout (renderer/shaders/pair_layout.glsl, shared with the shaders; the BVH
// node's record is renderer/shaders/bvh_node.glsl, checked in renderer/bvh/bvh.hpp), the pair
// record the vertex arrays read, and the checks that the C++ side lays them out as std430 does
// and as the vertex formats read them.
#include "renderer/shaders/pair_layout.glsl"

#include <cstddef>
#include <cstdint>

namespace oqbench::oq {

namespace pair_layout {
static_assert(BOX_TESTS_COUNTER + 1 < COUNTER_WORDS && TRIANGLE_TESTS_COUNTER + 1 < COUNTER_WORDS &&
              BOX_TESTS_COUNTER + 1 != TRIANGLE_TESTS_COUNTER && TRIANGLE_TESTS_COUNTER + 1 != BOX_TESTS_COUNTER);
}  // namespace pair_layout

// One pair as the pair vertex shader reads it (instanced attributes, one record per instance).
struct PairItem {
  std::int32_t x0, y0, x1, y1;  // ITEM_RECT_LOCATION
  std::uint32_t node;           // ITEM_NODE_LOCATION
  // A lower bound of the slab entry distance of every ray of the patch into the node's box (the
  // bits of a float; 0 where none is known: texture rays), for the early-out of the passes
  // (ITEM_NEAR_LOCATION).
  std::uint32_t near_bits;
  std::uint32_t pad[2];  // unused (32-byte records)
};
static_assert(sizeof(PairItem) == 32 && offsetof(PairItem, x0) == 0 && offsetof(PairItem, y1) == 12 &&
              offsetof(PairItem, node) == 16 && offsetof(PairItem, near_bits) == 20);

}  // namespace oqbench::oq
