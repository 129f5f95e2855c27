// The GL traversal kernels' GPU layout, one file for both sides: C++ includes it as a header
// (reference/gl_kernels/kernel_bvh.hpp, which checks every offset), the kernels have it assembled
// first (gl_traversal_kernel.cpp). After Aila and Laine's framework, a node holds the boxes of both
// its children, so one 64-byte fetch gives both slab tests: std430, four 16-byte rows.
#ifdef __cplusplus
#include <glm/glm.hpp>

#include <cstdint>
namespace oqbench::gl_kernels::kernel_layout {
using vec3 = glm::vec3;
using uint = std::uint32_t;
#define KERNEL_LAYOUT_CONST(name, value) inline constexpr int name = value;
#else
#define KERNEL_LAYOUT_CONST(name, value) const int name = value;
#endif

// An inner node of the Bvh: its two children's boxes and how to reach them. A child >= 0 is the
// index of an inner node in this array (0 is the root); a child < 0 is a leaf, ~child its first
// record in the kernel's triangle array, whose records run to the next end-of-leaf record
// (id == END_OF_LEAF). The framework's sentinel-terminated leaves, with the Bvh's slot order kept.
struct KernelNode {
  vec3 lo0;    // child 0's box
  int child0;  // inner node index, or ~(first triangle record) of a leaf
  vec3 hi0;
  int child1;
  vec3 lo1;  // child 1's box
  uint pad0;
  vec3 hi1;
  uint pad1;
};

#ifndef __cplusplus
// A closest hit as C++'s oqbench::Hit lays it out (16 bytes), so the results download as Hits.
struct KernelHit {
  float t;
  uint prim;
  float u;
  float v;
};
#endif

// Shader storage buffers of the kernels.
KERNEL_LAYOUT_CONST(KERNEL_NODE_BINDING, 0)      // KernelNode nodes[]
KERNEL_LAYOUT_CONST(KERNEL_TRIANGLE_BINDING, 1)  // GpuTriangle triangles[] (bvh_node.glsl), leaves ended by END_OF_LEAF
KERNEL_LAYOUT_CONST(KERNEL_RAY_BINDING, 2)       // Ray rays[] (ray_tests.glsl: C++'s Ray as it is)
KERNEL_LAYOUT_CONST(KERNEL_RESULT_BINDING, 3)    // KernelHit hits[] (closest) or uint occluded[] (any hit)
KERNEL_LAYOUT_CONST(KERNEL_COUNTER_BINDING, 4)   // uint counters[KERNEL_COUNTER_WORDS]
// The counters: 64-bit box and triangle tests as (low, high) word pairs.
KERNEL_LAYOUT_CONST(KERNEL_COUNTER_WORDS, 4)
KERNEL_LAYOUT_CONST(KERNEL_BOX_TESTS, 0)
KERNEL_LAYOUT_CONST(KERNEL_TRI_TESTS, 2)
// A node reference that is neither an inner node nor a leaf: the bottom of the traversal stack
// (the framework's EntrypointSentinel).
KERNEL_LAYOUT_CONST(KERNEL_SENTINEL, 0x76543210)

#undef KERNEL_LAYOUT_CONST
#ifdef __cplusplus
}  // namespace oqbench::gl_kernels::kernel_layout
#endif
