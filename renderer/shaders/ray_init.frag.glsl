// Secondary-ray initialisation: one shadow ray per G-buffer pixel whose surface faces the light,
// by make_shadow_rays' rule (renderer/core/secondary_rays.hpp; shadow_ray_init.glsl): origin =
// the surface point pushed along the viewer-side geometric normal by the shared offset
//   eps = 1e-5 * scene diagonal + 64 ulp(max |p_i|),
// direction = light - origin, tnear = 0, tfar = 1 - 1e-4. Background pixels, degenerate
// triangles and surfaces facing away from the light get inactive rays (tfar < tnear), which the
// composite leaves unlit.
//
// With the thesis's G-buffer surface (EXACT_SURFACE 0) the position error of the depth
// reconstruction is added to the offset: 4 depth steps at that distance (u_depth_error per z^2).
uniform float u_depth_error;  // (far - near) / (near * far) x the depth step (2^-24, 2^-16 for 16-bit)
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  write_no_shadow_ray();
  FrameSurface f;
  if (!frame_surface(px, f) || f.degenerate) return;
  if (!faces_light(f.p, f.ng)) return;
#if EXACT_SURFACE
  const vec3 o = offset_origin(f.p, f.ng);
#else
  const float dist = length(f.p - u_cam_org);
  const vec3 o = offset_origin(f.p, f.ng) + 4.0 * u_depth_error * dist * dist * f.ng;
#endif
  write_shadow_ray(o);
}
