// Shared by the pair passes of the OQ method (query and render): rays, the BVH in an SSBO, the
// triangles in BVH order; the ray record and the robust tests come from ray_tests.glsl, the camera's
// rays from camera_ray.glsl. The C++ side assembles "#version 450 core" + defines + bvh_node.glsl +
// pair_layout.glsl + ray_tests.glsl + camera_ray.glsl + this file + the stage's file
// with the defines RAY_SOURCE_CAMERA (1: primary rays generated from the camera uniforms, 0: rays
// read from the origin/direction textures), ANY_HIT (1: shadow rays, 0: closest hit),
// GPU_COUNTERS (1: count ray-box and ray-triangle tests with atomics), QUERY_STRIDE (1: every ray
// is queried) and ROBUST_NUMERICS (1, exact; 0: the plain float tests, an approximation).
//
// Framebuffer row y holds image row y (y = 0 the TOP row of the image, as in RayImage and
// PinholeCamera): nothing is flipped anywhere, the read-back rows come out in image order.

// The scene (GpuBvhNode: bvh_node.glsl; GpuTriangle and the binding points: pair_layout.glsl).
layout(std430, binding = NODE_BINDING) readonly buffer NodeBuffer { GpuBvhNode nodes[]; };
layout(std430, binding = TRIANGLE_BINDING) readonly buffer TriangleBuffer { GpuTriangle triangles[]; };

#if GPU_COUNTERS
// 64-bit counters as (low, high) pairs: box tests at BOX_TESTS_COUNTER, triangle tests at
// TRIANGLE_TESTS_COUNTER.
layout(std430, binding = COUNTER_BINDING) buffer CounterBuffer { uint counters[COUNTER_WORDS]; };
void count_tests(uint which, uint n) {
  if (n == 0u) return;
  const uint old = atomicAdd(counters[which], n);
  if (old + n < old) atomicAdd(counters[which + 1u], 1u);  // carry into the high word
}
#else
void count_tests(uint which, uint n) {}
#endif
const uint kBoxTests = uint(BOX_TESTS_COUNTER);
const uint kTriangleTests = uint(TRIANGLE_TESTS_COUNTER);

// The depth snapshot (GlPairPasses): the depth (hit distance x u_depth_scale; 0: an any-hit ray
// occluded; 1: nothing yet) of the render rounds drawn before this pass, kept with the early-out
// (u_early_out: its skips) or the batched queries (their depth test); 1.0 where none is kept.
uniform int u_early_out;
uniform int u_snapshot;
layout(binding = SNAPSHOT_UNIT) uniform sampler2D u_snapshot_depth;
float snapshot_depth(ivec2 px) { return u_snapshot != 0 ? texelFetch(u_snapshot_depth, px, 0).r : 1.0; }

#if RAY_SOURCE_CAMERA
bool load_ray(ivec2 px, out Ray r) {
  r = camera_ray(px);
  return true;
}
#else
// RayImage uploaded as two RGBA32F textures: (org, tnear) and (dir, tfar). Inactive rays have
// tfar < tnear; a zero direction hits nothing either.
layout(binding = RAY_ORG_UNIT) uniform sampler2D u_ray_org;
layout(binding = RAY_DIR_UNIT) uniform sampler2D u_ray_dir;
bool load_ray(ivec2 px, out Ray r) {
  const vec4 o = texelFetch(u_ray_org, px, 0);
  const vec4 d = texelFetch(u_ray_dir, px, 0);
  r.org = o.xyz;
  r.tnear = o.w;
  r.dir = d.xyz;
  r.tfar = d.w;
  return ray_is_castable(r);
}
#endif
