// Primary rays generated on the GPU from the camera uniforms, the same rays (bit for bit) as
// PinholeCamera's float directions on the CPU: the OQ method's camera rays (pair_common.glsl) and
// the GL traversal kernels' primary rays (reference/gl_kernels). Needs ray_tests.glsl before it.
// PinholeCamera: dir = normalize(forward + (x + 0.5 - W/2) du + (H/2 - y - 0.5) dv), evaluated in
// the same order as the C++ code and without fused multiply-adds.
uniform vec3 u_cam_org;
uniform vec3 u_cam_w;
uniform vec3 u_cam_du;
uniform vec3 u_cam_dv;
uniform ivec2 u_size;
Ray camera_ray(ivec2 px) {
  Ray r;
  precise float sx = float(px.x) + 0.5 - 0.5 * float(u_size.x);
  precise float sy = 0.5 * float(u_size.y) - float(px.y) - 0.5;
  precise vec3 d = u_cam_w + sx * u_cam_du + sy * u_cam_dv;
  precise float len2 = d.x * d.x + d.y * d.y + d.z * d.z;
  precise float inv_len = 1.0 / sqrt(len2);
  r.org = u_cam_org;
  r.dir = d * inv_len;
  r.tnear = 0.0;
  r.tfar = positive_infinity();
  return r;
}
