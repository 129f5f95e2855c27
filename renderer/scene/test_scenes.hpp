#pragma once
// Small deterministic procedural scenes for tests (the same triangles on every platform: no
// <random> distributions, whose output the standard leaves to the implementation).
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>

namespace oqbench {

// An n x n grid of quads (2 triangles each, checkered with 2 materials) on the plane y = 0 over
// [-1,1]^2 (x and z), normals +y, with 3 boxes (open at the bottom, 10 triangles each) standing
// on it for occlusion and shadows. 2 n^2 + 30 triangles. n >= 1.
Scene make_grid_scene(int n);

// `triangles` random triangles (each within 0.2 of its centre) inside the unit cube [0,1]^3.
// round(degenerate_fraction * triangles) of them, spread evenly, have exactly zero area in single
// precision: alternately a repeated corner and three collinear corners. Face normals.
Scene make_random_soup(std::size_t triangles, std::uint32_t seed, float degenerate_fraction = 0.f);
// A view of the soup's unit cube from in front (+z), looking down -z at its middle, 45 degrees.
CameraPose soup_camera_pose();

// A closed axis-aligned room [-size/2, size/2]^3 (6 walls of 2 triangles, inward normals, one
// material each) around one floating axis-aligned box (12 triangles, outward): axis-parallel rays
// from the centre hit wall diagonals and box edges exactly. 24 triangles. size > 0.
Scene make_box_room(float size);

// A UV sphere with smooth normals (see add_uv_sphere): 2 * segments * (rings - 1) triangles.
Scene make_uv_sphere(int segments, int rings, glm::vec3 centre, float radius);

// A hall with what a real interior has (Sibenik's nave): a floor 100 units long (x in [0, 100]),
// two arcades of pillars along it (z = +-6) carrying a wall band, aisles behind them (outer walls
// at z = +-12, a low roof at y = 8) seen through the openings, pillars between the light and the
// floors, and a carpet 5 mm thick along the nave (two surfaces a hair apart, far from the camera).
// The view hall_camera() looks down it from x = 1, with the light hall_light() high in the nave.
Scene make_arcade_hall();
glm::vec3 hall_light();
// Pose of the hall's view (near 0.01, far 150: the thesis's G-buffer needs a far plane).
CameraPose hall_camera_pose();

// The scene with every position p replaced by scale * p + offset (normals unchanged), for huge
// and tiny scene tests. scale > 0; name and source are kept.
Scene transformed(Scene s, float scale, glm::vec3 offset);

}  // namespace oqbench
