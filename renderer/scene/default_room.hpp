#pragma once
// The embedded default scene, built in code so that `oqbench` runs without any file: a closed
// 10 m x 5 m x 10 m room whose walls face inwards, each wall its own diffuse colour, with a mirror
// block, a glass sphere and a smooth tessellated torus knot (the only part whose size varies), lit
// by a point light below the ceiling. Every ray type (primary, shadow, reflection, refraction)
// finds something to do in it, and every ray leaving the camera hits something.
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <cstddef>

namespace oqbench {

struct DefaultRoomParams {
  // Triangles of the torus knot (the rest of the room adds about 9,000); honoured within 1% for
  // 2,000 and more. Allowed range [kMinObjectTriangles, kMaxObjectTriangles].
  std::size_t object_triangles = 100000;
  static constexpr std::size_t kMinObjectTriangles = 18;
  static constexpr std::size_t kMaxObjectTriangles = 20'000'000;
};

// Throws oqbench::InputError naming `object_triangles` when it is out of range.
Scene make_default_room(const DefaultRoomParams& params = {});
// The point light: below the ceiling, above the middle of the room.
glm::vec3 default_room_light();
// A view from near the front wall that sees the mirror, the sphere and the knot.
CameraPose default_room_camera();

}  // namespace oqbench
