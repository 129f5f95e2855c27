// Render pass: intersects the pixel's ray with the node's triangles (slots first..last of the
// reordered triangle array). The closest hit over all pairs of a pixel wins through the depth test
// (LESS) on the hit distance; any hit: the first hit ends the loop and writes depth 0. Pixels whose
// ray misses the node's box skip the loop (the pair is visible, but most of its patch's rays
// usually pass the box by; the slab test is conservative, so no hit is lost). With the early-out
// (u_early_out) a fragment also stops where the depth test would reject all it could find: an
// any-hit ray occluded in an earlier round, or a box (v_near, then the slab entry, both lower
// bounds of every hit distance inside it) that starts at or behind the earlier rounds' hit.
flat in uint v_node;
flat in float v_near;
uniform float u_depth_scale;
layout(location = 0) out uvec4 o_hit;  // Scene triangle id and the bits of u, v, t
void main() {
  Ray r;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (!load_ray(px, r)) discard;
  const float before = u_early_out != 0 ? snapshot_depth(px) : 1.0;
#if ANY_HIT
  if (before == 0.0) discard;
#else
  if (v_near * u_depth_scale >= before) discard;
#endif
  count_tests(kBoxTests, 1u);
  float entry;
  if (!ray_box(r, nodes[v_node].lo, nodes[v_node].hi, entry)) discard;
#if !ANY_HIT
  if (entry * u_depth_scale >= before) discard;
#endif
  const RayShear sh = ray_shear(r.dir);
  const uint first = nodes[v_node].first;
  const uint last = nodes[v_node].last;
  float best = r.tfar;
  uint id = 0xFFFFFFFFu;
  float bu = 0.0;
  float bv = 0.0;
  uint tested = 0u;
  for (uint k = first; k <= last; ++k) {
    if (triangles[k].degenerate != 0u) continue;
    ++tested;
    float t, u, v;
    if (!ray_triangle(r, sh, triangles[k].a, triangles[k].b, triangles[k].c, best, t, u, v)) continue;
    best = t;
    id = triangles[k].id;
    bu = u;
    bv = v;
#if ANY_HIT
    break;
#endif
  }
  count_tests(kTriangleTests, tested);
  if (id == 0xFFFFFFFFu) discard;
#if ANY_HIT
  gl_FragDepth = 0.0;
#else
  gl_FragDepth = best * u_depth_scale;
#endif
  o_hit = uvec4(id, floatBitsToUint(bu), floatBitsToUint(bv), floatBitsToUint(best));
}
