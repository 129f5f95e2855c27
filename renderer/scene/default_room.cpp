#include "renderer/scene/default_room.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/torus_knot.hpp"

#include <fmt/format.h>

namespace oqbench {
namespace {

// Room extent (metres, +y up): x and z in [-5, 5], y in [0, 5].
constexpr float kHalfWidth = 5.f;
constexpr float kHeight = 5.f;

Material diffuse(const char* name, glm::vec3 kd) {
  Material m;
  m.name = name;
  m.kd = kd;
  return m;
}

}  // namespace

Scene make_default_room(const DefaultRoomParams& params) {
  if (params.object_triangles < DefaultRoomParams::kMinObjectTriangles ||
      params.object_triangles > DefaultRoomParams::kMaxObjectTriangles)
    throw InputError(fmt::format("object_triangles: {} is out of range [{}, {}]", params.object_triangles,
                                 DefaultRoomParams::kMinObjectTriangles, DefaultRoomParams::kMaxObjectTriangles));
  Scene s;
  s.name = "default-room";
  s.source = "builtin:default-room";

  // Walls: one quad each, wound so the normals face into the room; shared edges use the same
  // corner values, so the room is closed (no ray escapes).
  const float w = kHalfWidth, h = kHeight;
  auto p = [&](int k) { return glm::vec3((k & 1) ? w : -w, (k & 2) ? h : 0.f, (k & 4) ? w : -w); };
  const std::uint32_t floor = add_material(s, diffuse("floor", {0.70f, 0.68f, 0.65f}));
  const std::uint32_t ceiling = add_material(s, diffuse("ceiling", {0.85f, 0.85f, 0.85f}));
  const std::uint32_t left = add_material(s, diffuse("wall-left", {0.75f, 0.20f, 0.20f}));
  const std::uint32_t right = add_material(s, diffuse("wall-right", {0.20f, 0.65f, 0.25f}));
  const std::uint32_t back = add_material(s, diffuse("wall-back", {0.25f, 0.35f, 0.75f}));
  const std::uint32_t front = add_material(s, diffuse("wall-front", {0.80f, 0.70f, 0.35f}));
  add_quad(s, p(0), p(1), p(5), p(4), {0, 1, 0}, floor);
  add_quad(s, p(2), p(3), p(7), p(6), {0, -1, 0}, ceiling);
  add_quad(s, p(0), p(2), p(6), p(4), {1, 0, 0}, left);
  add_quad(s, p(1), p(3), p(7), p(5), {-1, 0, 0}, right);
  add_quad(s, p(0), p(1), p(3), p(2), {0, 0, 1}, back);
  add_quad(s, p(4), p(5), p(7), p(6), {0, 0, -1}, front);

  // Mirror block standing on the floor at the back left, its mirror face towards the camera.
  // No bottom face: it would be coplanar with the floor and make closest hits ambiguous.
  Material mirror = diffuse("mirror", {0.05f, 0.05f, 0.05f});
  mirror.ks = glm::vec3(0.9f);
  mirror.ns = 1000.f;
  mirror.illum = 3;
  add_box(s, {-3.6f, 0.f, -3.3f}, {-2.0f, 2.5f, -3.0f}, add_material(s, mirror), Facing::outward, false);

  // Glass sphere floating 5 cm above the floor, in front of the middle.
  Material glass = diffuse("glass", {0.05f, 0.05f, 0.05f});
  glass.ks = glm::vec3(0.1f);
  glass.ns = 200.f;
  glass.d = 0.1f;
  glass.tf = glm::vec3(0.9f);
  glass.ni = 1.5f;
  glass.illum = 7;
  add_uv_sphere(s, 96, 48, {-0.6f, 0.9f, -0.8f}, 0.85f, add_material(s, glass));

  // The tessellated object: a (2,3) torus knot, about 2.7 m across, facing the camera.
  Material gold = diffuse("knot", {0.80f, 0.55f, 0.20f});
  gold.ks = glm::vec3(0.2f);
  gold.ns = 40.f;
  add_torus_knot(s, TorusKnot{}, torus_knot_segments(params.object_triangles), {2.2f, 1.6f, -2.0f}, 0.75f,
                 add_material(s, gold));

  s.has_vertex_normals = true;  // the sphere and the knot carry smooth normals
  s.source_vertices = count_distinct_positions(s.positions);
  return s;
}

glm::vec3 default_room_light() { return {0.f, kHeight - 0.4f, 0.5f}; }

CameraPose default_room_camera() {
  CameraPose c;
  c.position = {0.f, 1.7f, 4.2f};
  c.forward = glm::vec3(0.f, 1.3f, -1.5f) - c.position;
  c.up = {0.f, 1.f, 0.f};
  c.fov_y_deg = 60.f;
  c.near = 0.05f;
  c.far = 50.f;
  return c;
}

}  // namespace oqbench
