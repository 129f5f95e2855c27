// Query pass: does any ray of the patch hit the node's box before its current closest hit?
// Discards inactive pixels and misses; the depth test (LEQUAL, no depth writes) against the hit
// distances of the pairs rendered so far culls boxes that start behind the closest hit. Any hit:
// occluded pixels hold depth 0 and every query writes 0.5, so they never pass again. With the
// early-out (u_early_out), fragments that this depth test would cull anyway are discarded before
// their slab test: any-hit rays already occluded, and boxes whose nearest point (v_near) lies
// behind the hit so far (the snapshot equals the depth buffer during the queries). With batched
// queries (u_batched) the depth test is done here and each pair's passing samples are counted into
// PairSamples (renderer/oq/passes/batched_queries.hpp).
flat in uint v_node;
flat in ivec2 v_patch_origin;
flat in float v_near;
flat in uint v_item;  // the pair's position in its batch (batched queries)
uniform int u_batched;
layout(std430, binding = PAIR_SAMPLES_BINDING) buffer PairSamples { uint pair_samples[]; };
uniform float u_depth_scale;  // 2^-k: hit distance -> depth, exact in a 32-bit float depth buffer
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
#if QUERY_STRIDE > 1
  // Approximate: only every QUERY_STRIDE-th ray in x and y of the patch, from its first pixel,
  // is tested (OqParams::query_stride); every patch keeps at least that one.
  const ivec2 d = px - v_patch_origin;
  if (d.x % QUERY_STRIDE != 0 || d.y % QUERY_STRIDE != 0) discard;
#endif
  Ray r;
  if (!load_ray(px, r)) discard;
  const float before = snapshot_depth(px);
  if (u_early_out != 0) {
#if ANY_HIT
    if (before == 0.0) discard;
#else
    if (v_near * u_depth_scale > before) discard;
#endif
  }
  count_tests(kBoxTests, 1u);
  float entry;
  if (!ray_box(r, nodes[v_node].lo, nodes[v_node].hi, entry)) discard;
#if ANY_HIT
  const float depth = 0.5;
#else
  const float depth = min(max(entry, 0.0) * u_depth_scale, 1.0);  // as GL clamps gl_FragDepth
#endif
  if (u_batched != 0) {
    // The pass's depth test (LEQUAL) here, against the snapshot, which equals the depth buffer
    // during step 3: the same samples pass as in an occlusion query.
    if (depth <= before) atomicAdd(pair_samples[v_item], 1u);
    discard;
  }
  gl_FragDepth = depth;
}
