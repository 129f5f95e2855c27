// The patch rectangle of one query pair: a 4-vertex strip from gl_VertexID, its rectangle
// (x0, y0, x1, y1 in pixels, half-open) and BVH node from instanced attributes, so a batch of
// pairs is one buffer and either one draw per pair (queries) or one instanced draw (rendering).
// Assembled after pair_layout.glsl (the attribute locations).
layout(location = ITEM_RECT_LOCATION) in ivec4 a_rect;
layout(location = ITEM_NODE_LOCATION) in uint a_node;
layout(location = ITEM_NEAR_LOCATION) in uint a_near;  // PairItem::near_bits
uniform ivec2 u_size;
flat out uint v_node;
flat out ivec2 v_patch_origin;  // the rectangle's first pixel (query_stride samples from it)
flat out float v_near;          // a lower bound of every slab entry of the pair (0: none known)
flat out uint v_item;           // the instance: the pair's position in a batched draw
void main() {
  const vec2 p = vec2((gl_VertexID & 1) != 0 ? a_rect.z : a_rect.x,
                      (gl_VertexID & 2) != 0 ? a_rect.w : a_rect.y);
  gl_Position = vec4(p / vec2(u_size) * 2.0 - 1.0, 0.0, 1.0);
  v_node = a_node;
  v_patch_origin = a_rect.xy;
  v_near = uintBitsToFloat(a_near);
  v_item = uint(gl_InstanceID);
}
