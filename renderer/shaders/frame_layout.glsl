// The frame path's GPU layout, one file for both sides: C++ includes it as a header
// (renderer/oq/frame/frame_layout.hpp), the frame path's shaders have it assembled first
// (frame_path.cpp). The material struct (std430: six 16-byte rows), the buffer binding points and
// the texture units of the full-screen passes are defined here once; C++ checks sizes and offsets.
#ifdef __cplusplus
#include <glm/glm.hpp>
namespace oqbench::oq::frame_layout {
using vec4 = glm::vec4;
#define FRAME_LAYOUT_CONST(name, value) inline constexpr int name = value;
#else
#define FRAME_LAYOUT_CONST(name, value) const int name = value;
#endif

// A material of the scene, as the G-buffer and the reflection passes read it.
struct GpuMaterial {
  vec4 kd_d;            // diffuse, opacity
  vec4 ks_ns;           // specular, exponent
  vec4 ka_ni;           // ambient, index of refraction
  vec4 ke_illum;        // emission, illumination model
  vec4 mirror_fresnel;  // mirror weight (0: no reflection rays), ior when Fresnel-weighted else 0
  vec4 optics;          // x: weight of the surface's own Phong term, y: 1 = takes direct light
};

// Shader storage buffers.
FRAME_LAYOUT_CONST(MATERIAL_BINDING, 2)  // GpuMaterial materials[]
FRAME_LAYOUT_CONST(VERTEX_BINDING, 7)    // per corner: position, normal, material id bits, pad
FRAME_LAYOUT_CONST(VERTEX_FLOATS, 8)     // floats per corner in VERTEX_BINDING

// Texture units of the full-screen passes. The G-buffer and the triangle ids keep theirs in every
// pass; units 7-13 carry each pass's own ray textures (the pass's comment says which).
FRAME_LAYOUT_CONST(DEPTH_UNIT, 0)
FRAME_LAYOUT_CONST(NORMAL_UNIT, 1)
FRAME_LAYOUT_CONST(DIFFUSE_UNIT, 2)
FRAME_LAYOUT_CONST(SPECULAR_UNIT, 3)
FRAME_LAYOUT_CONST(DIRECT_UNIT, 4)               // the Phong pass's output (composite)
FRAME_LAYOUT_CONST(PRIMARY_SHADOW_HITS_UNIT, 5)  // the bounce-0 shadow pairing's hit target (composite)
FRAME_LAYOUT_CONST(TRIANGLE_UNIT, 6)             // Scene triangle ids (resolved by the visibility pass)
FRAME_LAYOUT_CONST(RAYS_ORG_UNIT, 7)             // a ray set: (origin, tnear)
FRAME_LAYOUT_CONST(RAYS_DIR_UNIT, 8)             //            (direction, tfar)
FRAME_LAYOUT_CONST(HITS_UNIT, 9)                 //            its hit target (id, u, v, t bits)
FRAME_LAYOUT_CONST(REFLECTED_UNIT, 9)            // the composite's sum of the reflection bounces
FRAME_LAYOUT_CONST(THROUGHPUT_UNIT, 10)          // reflection weights
FRAME_LAYOUT_CONST(SHADOW_ORG_UNIT, 11)          // the shadow rays at a bounce's hits
FRAME_LAYOUT_CONST(SHADOW_DIR_UNIT, 12)
FRAME_LAYOUT_CONST(SHADOW_HITS_UNIT, 13)

#undef FRAME_LAYOUT_CONST
#ifdef __cplusplus
}  // namespace oqbench::oq::frame_layout
#endif
