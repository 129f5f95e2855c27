// The thesis's G-buffer: depth (the depth attachment), the normal in spherical coordinates (RG16F),
// diffuse rgb + opacity (RGBA8), specular rgb + shininess / 1000 (RGBA8); with OPTICAL (a ray plan
// with mirror or glass channels) the optical properties (RGB16F: transparency, index of refraction,
// illumination model); with TRIANGLE_ID (frames with reflection rays, or the exact surface) also
// the Scene triangle id (R32UI). Assembled after frame_layout.glsl.
layout(std430, binding = MATERIAL_BINDING) readonly buffer MaterialBuffer { GpuMaterial materials[]; };
in vec3 v_position;  // relative to the eye
in vec3 v_normal;
flat in uint v_material;
layout(location = 0) out vec2 o_normal;
layout(location = 1) out vec4 o_diffuse;
layout(location = 2) out vec4 o_specular;
#if OPTICAL
layout(location = 3) out vec3 o_optical;
#endif
#if TRIANGLE_ID
layout(location = 4) out uint o_triangle;
#endif
void main() {
  vec3 n = normalize(v_normal);
  if (dot(n, v_position) > 0.0) n = -n;  // the viewer's side of the surface
  o_normal = vec2(acos(clamp(n.z, -1.0, 1.0)), atan(n.y, n.x));
  const GpuMaterial m = materials[v_material];
  o_diffuse = vec4(m.kd_d.rgb, m.kd_d.a);
  o_specular = vec4(m.ks_ns.rgb, clamp(m.ks_ns.a / 1000.0, 0.0, 1.0));
#if OPTICAL
  o_optical = vec3(1.0 - m.kd_d.a, m.ka_ni.a, m.ke_illum.a);
#endif
#if TRIANGLE_ID
  o_triangle = uint(gl_PrimitiveID);  // one glDrawArrays over the Scene's triangles, in order
#endif
}
