// The BVH node and triangle as the GPU reads them, one definition for both sides: C++ includes
// this file as a header (renderer/bvh/bvh.hpp, where BvhNode adds its methods to GpuBvhNode and
// every offset is checked), the pair shaders have it assembled first
// (renderer/oq/passes/pair_programs.cpp), so Bvh::nodes() is uploaded as it is (OqGpuScene); the
// GL traversal kernels read their triangles as GpuTriangle too (reference/gl_kernels). std430: the
// node four 16-byte rows, the triangle three, no implicit padding.
#ifdef __cplusplus
#include <glm/glm.hpp>

#include <cstdint>
namespace oqbench::bvh_layout {
using vec3 = glm::vec3;
using uint = std::uint32_t;
#define BVH_NODE_INIT(value) = value
#else
#define BVH_NODE_INIT(value)
#endif

struct GpuBvhNode {
  vec3 lo BVH_NODE_INIT(vec3(0.0));  // box of the node's triangles
  uint first BVH_NODE_INIT(0u);      // first slot in Bvh::triangle_indices()
  vec3 hi BVH_NODE_INIT(vec3(0.0));
  uint last BVH_NODE_INIT(0u);   // last slot in Bvh::triangle_indices() (inclusive)
  int left BVH_NODE_INIT(-1);    // children (-1 for a leaf); right == left + 1
  int right BVH_NODE_INIT(-1);
  int parent BVH_NODE_INIT(-1);  // -1 for the root
  int depth BVH_NODE_INIT(0);    // root = 0
  int axis BVH_NODE_INIT(-1);    // split axis 0/1/2 of an inner node, -1 for a leaf
  uint pad0 BVH_NODE_INIT(0u);   // keep the record at four 16-byte rows
  uint pad1 BVH_NODE_INIT(0u);
  uint pad2 BVH_NODE_INIT(0u);
};

// Triangle slot k of the BVH's reordered array: corners, the Scene triangle id and a flag that
// marks degenerate triangles (zero area in single precision), which never hit.
struct GpuTriangle {
  vec3 a;
  uint id;
  vec3 b;
  uint degenerate;
  vec3 c;
  uint pad;
};

#undef BVH_NODE_INIT
#ifdef __cplusplus
}  // namespace oqbench::bvh_layout
#endif
