// The pair passes' GPU layout, one file for both sides: C++ includes it as a header
// (renderer/oq/passes/pair_layout.hpp, which checks sizes and offsets), the pair shaders and the
// live-patch pass have it assembled first, after bvh_node.glsl (pair_programs.cpp,
// gpu_live_patches.cpp). The shader storage buffer binding points, the texture units and the pair
// vertex shader's attribute locations are defined here once.
#ifdef __cplusplus
#include <glm/glm.hpp>

#include <cstdint>
namespace oqbench::oq::pair_layout {
using vec3 = glm::vec3;
using uint = std::uint32_t;
#define PAIR_LAYOUT_CONST(name, value) inline constexpr int name = value;
#else
#define PAIR_LAYOUT_CONST(name, value) const int name = value;
#endif

// Shader storage buffers of the pair passes: the scene (OqGpuScene), the GPU test counters and
// the batched queries' sample counts (GlPairPasses).
PAIR_LAYOUT_CONST(NODE_BINDING, 0)          // GpuBvhNode nodes[]: Bvh::nodes() as they are
PAIR_LAYOUT_CONST(TRIANGLE_BINDING, 1)      // GpuTriangle triangles[]: in the BVH's slot order
PAIR_LAYOUT_CONST(COUNTER_BINDING, 3)       // uint counters[COUNTER_WORDS] (GPU_COUNTERS)
PAIR_LAYOUT_CONST(PAIR_SAMPLES_BINDING, 4)  // uint pair_samples[]: per pair of a batch, its passing samples
// The test counters: 64-bit counts as (low, high) word pairs.
PAIR_LAYOUT_CONST(COUNTER_WORDS, 4)
PAIR_LAYOUT_CONST(BOX_TESTS_COUNTER, 0)       // ray-box tests: words 0, 1
PAIR_LAYOUT_CONST(TRIANGLE_TESTS_COUNTER, 2)  // ray-triangle tests: words 2, 3

// Texture units of the pair passes.
PAIR_LAYOUT_CONST(RAY_ORG_UNIT, 0)   // texture rays (RGBA32F): (origin, tnear)
PAIR_LAYOUT_CONST(RAY_DIR_UNIT, 1)   //                         (direction, tfar)
PAIR_LAYOUT_CONST(SNAPSHOT_UNIT, 2)  // the depth snapshot (early-out rounds, batched queries)

// The live-patch pass (live_patches.comp.glsl) reads the rays at RAY_ORG_UNIT / RAY_DIR_UNIT and
// these buffers, by SPH index:
PAIR_LAYOUT_CONST(PATCH_RECT_BINDING, 4)  // ivec4 patches[]: x0, y0, x1, y1
PAIR_LAYOUT_CONST(PATCH_LEAF_BINDING, 5)  // uint leaf_flags[]: 1 for an SPH leaf
PAIR_LAYOUT_CONST(LIVE_PATCH_BINDING, 6)  // uint live[]: 1 for a leaf holding a live ray (written)

// The pair vertex shader's instanced attributes (PairItem, renderer/oq/passes/pair_layout.hpp).
PAIR_LAYOUT_CONST(ITEM_RECT_LOCATION, 0)  // ivec4: the patch rectangle x0, y0, x1, y1 (half-open)
PAIR_LAYOUT_CONST(ITEM_NODE_LOCATION, 1)  // uint: the BVH node
PAIR_LAYOUT_CONST(ITEM_NEAR_LOCATION, 2)  // uint: the bits of a float lower bound of its slab entries

#undef PAIR_LAYOUT_CONST
#ifdef __cplusplus
}  // namespace oqbench::oq::pair_layout
#endif
