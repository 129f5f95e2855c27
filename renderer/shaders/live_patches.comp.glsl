// Live patches of rays built on the GPU: every pixel whose ray is castable (tfar >= tnear, a
// non-zero direction, as pair_common.glsl's load_ray) marks the SPH leaf holding it. The C++ side
// (renderer/oq/passes/gpu_live_patches.cpp) reads the leaf flags back and marks their ancestors.
// Assembled after pair_layout.glsl (the units and binding points).
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = RAY_ORG_UNIT) uniform sampler2D u_ray_org;  // (org, tnear)
layout(binding = RAY_DIR_UNIT) uniform sampler2D u_ray_dir;  // (dir, tfar)
layout(std430, binding = PATCH_RECT_BINDING) readonly buffer PatchBuffer { ivec4 patches[]; };  // x0, y0, x1, y1
layout(std430, binding = PATCH_LEAF_BINDING) readonly buffer LeafBuffer { uint leaf_flags[]; };
layout(std430, binding = LIVE_PATCH_BINDING) writeonly buffer LiveBuffer { uint live[]; };
uniform ivec2 u_size;

bool inside(ivec4 r, ivec2 p) { return p.x >= r.x && p.x < r.z && p.y >= r.y && p.y < r.w; }

void main() {
  const ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (px.x >= u_size.x || px.y >= u_size.y) return;
  const vec4 o = texelFetch(u_ray_org, px, 0);
  const vec4 d = texelFetch(u_ray_dir, px, 0);
  if (!(d.w >= o.w) || (d.x == 0.0 && d.y == 0.0 && d.z == 0.0)) return;
  // Down the quadtree (children of i at 4i+1 .. 4i+4) to the leaf containing the pixel.
  uint i = 0u;
  while (leaf_flags[i] == 0u) {
    uint next = i;
    for (uint k = 1u; k <= 4u; ++k)
      if (inside(patches[4u * i + k], px)) {
        next = 4u * i + k;
        break;
      }
    if (next == i) break;  // cannot happen: the children partition their parent
    i = next;
  }
  live[i] = 1u;  // every writer stores the same value
}
