// Aila and Laine's while-while traversal (HPG 2009; their framework's Fermi kernels), one ray per
// invocation over the Bvh as KernelNode (kernel_layout.glsl), nearest child first, with a
// per-invocation stack of (node, entry distance) in shared memory. No persistent threads: on llvmpipe they were
// slower and gave wrong hits (docs/gl-kernels.md). Assembled after kernel_extensions.glsl,
// bvh_node.glsl, kernel_layout.glsl, ray_tests.glsl and camera_ray.glsl, with the defines
//   SPECULATIVE  0: while-while; 1: speculative while-while (a leaf found while traversing inner
//                nodes is postponed and inner traversal goes on until every invocation of the
//                subgroup holds one: ARB_shader_group_vote's anyInvocationARB where the driver has
//                it, else each invocation on its own)
//   ANY_HIT      1: occlusion over (tnear, tfar), the first hit ends the ray; 0: closest hit
//   RAY_SOURCE_CAMERA  1: primary rays from the camera uniforms (camera_ray.glsl); 0: rays[]
//   COUNT_WORK   1: box and triangle tests counted per ray, added with atomics at its end
//   STACK_SIZE   the stack's entries (the Bvh's depth + 2)
//   LOCAL_SIZE   invocations a work group (as many as the stacks' shared memory allows, up to 64)
// The tests are the OQ method's robust ones (ray_tests.glsl, ROBUST_NUMERICS 1), and the order,
// the culling of popped nodes and what is counted are truth's (reference/truth_caster.cpp): the
// root's box, then both children of every inner node visited; every triangle record of every leaf
// visited; a popped node is skipped when its box starts beyond the closest hit so far.
layout(local_size_x = LOCAL_SIZE) in;

layout(std430, binding = KERNEL_NODE_BINDING) readonly buffer NodeBuffer { KernelNode nodes[]; };
layout(std430, binding = KERNEL_TRIANGLE_BINDING) readonly buffer TriangleBuffer { GpuTriangle triangles[]; };
layout(std430, binding = KERNEL_RAY_BINDING) readonly buffer RayBuffer { Ray rays[]; };
#if ANY_HIT
layout(std430, binding = KERNEL_RESULT_BINDING) writeonly buffer ResultBuffer { uint occluded[]; };
#else
layout(std430, binding = KERNEL_RESULT_BINDING) writeonly buffer ResultBuffer { KernelHit hits[]; };
#endif
layout(std430, binding = KERNEL_COUNTER_BINDING) buffer CounterBuffer { uint counters[KERNEL_COUNTER_WORDS]; };

uniform uint u_ray_count;
uniform vec3 u_root_lo;  // the root's box
uniform vec3 u_root_hi;
uniform int u_root;      // 0: the root is inner node 0; < 0: the root is a leaf (~its first record)
uniform int u_width;     // RAY_SOURCE_CAMERA: ray i is pixel (i % u_width, i / u_width)

const uint kEndOfLeaf = 0xFFFFFFFFu;

#if SPECULATIVE && defined(GL_ARB_shader_group_vote)
bool all_hold_a_leaf(bool holds) { return !anyInvocationARB(!holds); }
#else
bool all_hold_a_leaf(bool holds) { return holds; }
#endif

void add_count(uint which, uint n) {
  if (n == 0u) return;
  const uint old = atomicAdd(counters[which], n);
  if (old + n < old) atomicAdd(counters[which + 1u], 1u);  // carry into the high word
}

bool load_ray(uint i, out Ray r) {
#if RAY_SOURCE_CAMERA
  r = camera_ray(ivec2(int(i % uint(u_width)), int(i / uint(u_width))));
  return true;
#else
  r = rays[i];
  return ray_is_castable(r);
#endif
}

// The traversal stacks, in shared memory, entry k of invocation j at k * LOCAL_SIZE + j: a private
// array indexed by a variable costs llvmpipe in proportion to its length at every access (the
// kernel ran 2.3x slower with 43 more entries), shared memory an indexed load; one array of pairs
// is a load a pop, not two.
shared ivec2 stack[STACK_SIZE * LOCAL_SIZE];  // (node, bits of its box's entry distance)
uint slot(int entry) { return uint(entry) * uint(LOCAL_SIZE) + gl_LocalInvocationIndex; }

// The traversal state of one ray, a local of trace() passed on to the steps.
struct State {
  int sp;  // entries on this invocation's stack
  float best;  // the closest hit so far (the ray's tfar until one is found)
  uint box_tests;
  uint tri_tests;
  uint hit_prim;
  float hit_u, hit_v;
};

// The next pending node whose box starts before the closest hit, or the sentinel.
int pop(inout State st) {
  int next = KERNEL_SENTINEL;
  while (st.sp > 0) {
    --st.sp;
    const ivec2 e = stack[slot(st.sp)];
    if (!(intBitsToFloat(e.y) > st.best)) {
      next = e.x;
      break;
    }
  }
  return next;
}

// Tests both children of inner node `index`; returns the next node (the nearer child hit, the
// farther one pushed; neither: popped).
int step_inner(inout State st, Ray r, BoxRay br, int index) {
  const KernelNode n = nodes[index];
  float e0, e1;
  const bool h0 = ray_box_prepared(br, r.tnear, st.best, n.lo0, n.hi0, e0);
  const bool h1 = ray_box_prepared(br, r.tnear, st.best, n.lo1, n.hi1, e1);
  st.box_tests += 2u;
  if (h0 && h1) {
    const bool first0 = e0 <= e1;
    stack[slot(st.sp)] = ivec2(first0 ? n.child1 : n.child0, floatBitsToInt(first0 ? e1 : e0));
    ++st.sp;
    return first0 ? n.child0 : n.child1;
  }
  if (h0 || h1) return h0 ? n.child0 : n.child1;
  return pop(st);
}

// Intersects the records of the leaf `leaf` (< 0); true when an any-hit ray is occluded.
bool intersect_leaf(inout State st, Ray r, RayShear sh, int leaf) {
  bool occluded_now = false;
  const uint leaf_start_tests = st.tri_tests;
  for (uint k = uint(~leaf);; ++k) {
    const GpuTriangle tri = triangles[k];
    if (tri.id == kEndOfLeaf) break;
    ++st.tri_tests;
    if (tri.degenerate != 0u) continue;
    float t, u, v;
    if (!ray_triangle(r, sh, tri.a, tri.b, tri.c, st.best, t, u, v)) continue;
    st.best = t;
    st.hit_prim = tri.id;
    st.hit_u = u;
    st.hit_v = v;
#if ANY_HIT
    occluded_now = true;
    break;
#endif
  }
#if ANY_HIT && COUNT_WORK
  // Counted as truth counts: every triangle of the leaf, also those after the hit that ended it.
  if (occluded_now)
    for (uint k = uint(~leaf) + st.tri_tests - leaf_start_tests; triangles[k].id != kEndOfLeaf; ++k) ++st.tri_tests;
#endif
  return occluded_now;
}

bool is_inner(int node) { return node >= 0 && node != KERNEL_SENTINEL; }

void traverse(inout State st, Ray r) {
  const RayShear sh = ray_shear(r.dir);
  const BoxRay br = box_ray(r);
  float entry;
  st.box_tests = 1u;
  int node = ray_box(r, u_root_lo, u_root_hi, entry) ? u_root : KERNEL_SENTINEL;
#if SPECULATIVE
  int leaf = 0;  // a postponed leaf (< 0), or none (>= 0)
  if (node < 0) {  // a root that is a leaf
    leaf = node;
    node = pop(st);
  }
  while (node != KERNEL_SENTINEL || leaf < 0) {
    while (is_inner(node)) {
      node = step_inner(st, r, br, node);
      if (node < 0 && leaf >= 0) {  // the first leaf: postponed, inner traversal goes on
        leaf = node;
        node = pop(st);
      }
      if (all_hold_a_leaf(leaf < 0)) break;
    }
    while (leaf < 0) {
      if (intersect_leaf(st, r, sh, leaf)) {  // occluded: done (no leaf is left pending either)
        node = KERNEL_SENTINEL;
        leaf = 0;
        break;
      }
      leaf = node;  // another leaf was reached: processed next
      if (node < 0) node = pop(st);
    }
  }
#else
  while (node != KERNEL_SENTINEL) {
    while (is_inner(node)) node = step_inner(st, r, br, node);
    while (node < 0) node = intersect_leaf(st, r, sh, node) ? KERNEL_SENTINEL : pop(st);
  }
#endif
}

void trace(uint i) {
  Ray r;
  State st;
  st.sp = 0;
  st.box_tests = 0u;
  st.tri_tests = 0u;
  st.hit_prim = kEndOfLeaf;
  st.hit_u = 0.0;
  st.hit_v = 0.0;
  const bool live = load_ray(i, r);
  st.best = r.tfar;
  if (live) traverse(st, r);
#if ANY_HIT
  occluded[i] = st.hit_prim != kEndOfLeaf ? 1u : 0u;
#else
  if (st.hit_prim != kEndOfLeaf)
    hits[i] = KernelHit(st.best, st.hit_prim, st.hit_u, st.hit_v);
  else
    hits[i] = KernelHit(positive_infinity(), kEndOfLeaf, 0.0, 0.0);
#endif
#if COUNT_WORK
  add_count(uint(KERNEL_BOX_TESTS), st.box_tests);
  add_count(uint(KERNEL_TRI_TESTS), st.tri_tests);
#endif
}

void main() {
  // Work groups run on in y past GL's 65,535 in x.
  const uint i = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * uint(LOCAL_SIZE) + gl_LocalInvocationID.x;
  if (i < u_ray_count) trace(i);
}
