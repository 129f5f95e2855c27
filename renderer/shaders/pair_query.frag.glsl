// Query pass: does any ray of the patch hit the node's box before its current closest hit?
// Discards inactive pixels and misses; the depth test (LEQUAL, no depth writes) against the hit
// distances of the pairs rendered so far culls boxes that start behind the closest hit. Any hit:
// occluded pixels hold depth 0 and every query writes 0.5, so they never pass again. With the
// early-out (u_early_out), fragments that this depth test would cull anyway are discarded before
// their slab test: any-hit rays already occluded, and boxes whose nearest point (v_near) lies
// behind the hit so far (the snapshot equals the depth buffer during the queries).
flat in uint v_node;
flat in ivec2 v_patch_origin;
flat in float v_near;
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
#if ANY_HIT
  if (snapshot_depth(px) == 0.0) discard;
#else
  if (v_near * u_depth_scale > snapshot_depth(px)) discard;
#endif
  count_tests(kBoxTests, 1u);
  float entry;
  if (!ray_box(r, nodes[v_node].lo, nodes[v_node].hi, entry)) discard;
#if ANY_HIT
  gl_FragDepth = 0.5;
#else
  gl_FragDepth = max(entry, 0.0) * u_depth_scale;
#endif
}
