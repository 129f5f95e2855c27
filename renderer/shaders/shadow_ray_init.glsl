// What the frame path's two shadow-ray init passes share (assembled after frame_common.glsl for
// ray_init.frag.glsl, the shadow rays of the primary surface, and reflect_shadow_init.frag.glsl,
// those at a reflection bounce's hits): make_shadow_rays' rule (renderer/core/secondary_rays.hpp)
// of a ray toward the light, written into the RGBA32F origin / direction targets (the 4th channels
// carry tnear / tfar), and its inactive ray (tfar < tnear), which is never cast and leaves the
// pixel unlit.
uniform vec3 u_light;
layout(location = 0) out vec4 o_origin;
layout(location = 1) out vec4 o_direction;

void write_no_shadow_ray() {
  o_origin = vec4(0.0);
  o_direction = vec4(0.0, 0.0, 1.0, -1.0);
}

// Whether a surface at p with geometric normal ng (on the incoming side) faces the light.
bool faces_light(vec3 p, vec3 ng) { return dot(ng, u_light - p) > 0.0; }

// The shadow ray from the (offset) origin: direction = light - origin, tnear 0, tfar 1 - 1e-4.
void write_shadow_ray(vec3 origin) {
  o_origin = vec4(origin, 0.0);
  o_direction = vec4(u_light - origin, 1.0 - 1.0e-4);
}
