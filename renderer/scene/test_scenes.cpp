#include "renderer/scene/test_scenes.hpp"

#include "renderer/scene/mesh_builder.hpp"

#include <cmath>
#include <stdexcept>

namespace oqbench {
namespace {

Material diffuse(const char* name, glm::vec3 kd) {
  Material m;
  m.name = name;
  m.kd = kd;
  return m;
}

void finish(Scene& s, const char* name, bool smooth) {
  s.name = name;
  s.source = std::string("builtin:") + name;
  s.has_vertex_normals = smooth;
  s.source_vertices = count_distinct_positions(s.positions);
}

// xorshift32 with a fixed mapping to floats: reproducible everywhere.
class Xorshift {
 public:
  explicit Xorshift(std::uint32_t seed) : state_(seed ? seed : 0x9E3779B9u) {}
  std::uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  // Uniform in [0, 1) on a grid of 2^-16: sums of a few such values stay exact in float.
  float unit() { return float(next() >> 16) * (1.f / 65536.f); }
  glm::vec3 unit3() { return {unit(), unit(), unit()}; }

 private:
  std::uint32_t state_;
};

}  // namespace

Scene make_grid_scene(int n) {
  if (n < 1) throw std::invalid_argument("make_grid_scene: n must be >= 1");
  Scene s;
  const std::uint32_t light = add_material(s, diffuse("grid-light", {0.8f, 0.8f, 0.8f}));
  const std::uint32_t dark = add_material(s, diffuse("grid-dark", {0.3f, 0.3f, 0.3f}));
  const std::uint32_t red = add_material(s, diffuse("box-red", {0.8f, 0.2f, 0.2f}));
  const std::uint32_t blue = add_material(s, diffuse("box-blue", {0.2f, 0.3f, 0.8f}));
  // Cell corners from integer coordinates, so that neighbouring cells share exact positions.
  auto at = [n](int i) { return i == n ? 1.f : -1.f + 2.f * float(i) / float(n); };
  const glm::vec3 up(0.f, 1.f, 0.f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      add_quad(s, {at(i), 0.f, at(j)}, {at(i + 1), 0.f, at(j)}, {at(i + 1), 0.f, at(j + 1)}, {at(i), 0.f, at(j + 1)},
               up, (i + j) % 2 ? dark : light);
  add_box(s, {-0.6f, 0.f, -0.4f}, {-0.3f, 0.5f, -0.1f}, red, Facing::outward, false);
  add_box(s, {0.3f, 0.f, 0.1f}, {0.5f, 0.25f, 0.5f}, blue, Facing::outward, false);
  add_box(s, {0.05f, 0.f, -0.7f}, {0.2f, 0.15f, -0.55f}, red, Facing::outward, false);
  finish(s, "grid", false);
  return s;
}

Scene make_random_soup(std::size_t triangles, std::uint32_t seed, float degenerate_fraction) {
  if (!(degenerate_fraction >= 0.f && degenerate_fraction <= 1.f))
    throw std::invalid_argument("make_random_soup: degenerate_fraction must be in [0, 1]");
  Scene s;
  const std::uint32_t m0 = add_material(s, diffuse("soup-a", {0.7f, 0.6f, 0.3f}));
  const std::uint32_t m1 = add_material(s, diffuse("soup-b", {0.3f, 0.6f, 0.7f}));
  Xorshift rng(seed);
  // k = round(n f) degenerate triangles, evenly spread: triangle i is one when floor(i k / n)
  // steps (integer arithmetic, so the total is exactly k).
  const std::uint64_t n = triangles;
  const std::uint64_t k = std::uint64_t(std::llround(double(n) * double(degenerate_fraction)));
  std::size_t degenerate = 0;
  for (std::size_t i = 0; i < triangles; ++i) {
    const bool make_degenerate = (std::uint64_t(i + 1) * k) / n > (std::uint64_t(i) * k) / n;
    // Centre in [0.2, 0.8)^3, corner offsets in [-0.2, 0.2)^3: all within the unit cube.
    const glm::vec3 centre = glm::vec3(0.2f) + 0.6f * rng.unit3();
    auto offset = [&] { return 0.4f * rng.unit3() - glm::vec3(0.2f); };
    glm::vec3 a = centre + offset(), b = centre + offset(), c = centre + offset();
    if (make_degenerate) {
      if (degenerate % 2 == 0) {
        c = b;  // repeated corner
      } else {
        // Collinear: a + k d with a on a 2^-17 grid and d on a 2^-10 grid (|d_i| <= 1/8): every
        // sum, difference and product is exact in float (with or without FMA), so e1 x e2 is
        // exactly zero.
        a = glm::vec3(0.25f) + 0.5f * rng.unit3();
        const glm::vec3 d = glm::floor(256.f * rng.unit3()) / 1024.f - glm::vec3(0.125f);
        b = a + d;
        c = a + 2.f * d;
      }
      ++degenerate;
    }
    add_flat_triangle(s, a, b, c, i % 2 ? m1 : m0);
  }
  finish(s, "random-soup", false);
  return s;
}

Scene make_box_room(float size) {
  if (!(size > 0.f) || !std::isfinite(size))
    throw std::invalid_argument("make_box_room: size must be positive and finite");
  Scene s;
  const float h = 0.5f * size;
  const glm::vec3 colours[6] = {{0.8f, 0.2f, 0.2f}, {0.2f, 0.8f, 0.2f}, {0.8f, 0.8f, 0.8f},
                                {0.6f, 0.6f, 0.6f}, {0.2f, 0.2f, 0.8f}, {0.8f, 0.8f, 0.2f}};
  const char* names[6] = {"wall-x-", "wall-x+", "floor", "ceiling", "wall-z-", "wall-z+"};
  std::uint32_t ids[6];
  for (int k = 0; k < 6; ++k) ids[k] = add_material(s, diffuse(names[k], colours[k]));
  const glm::vec3 lo(-h), hi(h);
  // One quad per wall, normals into the room; each wall gets its own material.
  auto p = [&](int k) { return glm::vec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z); };
  add_quad(s, p(0), p(2), p(6), p(4), {1, 0, 0}, ids[0]);
  add_quad(s, p(1), p(3), p(7), p(5), {-1, 0, 0}, ids[1]);
  add_quad(s, p(0), p(1), p(5), p(4), {0, 1, 0}, ids[2]);
  add_quad(s, p(2), p(3), p(7), p(6), {0, -1, 0}, ids[3]);
  add_quad(s, p(0), p(1), p(3), p(2), {0, 0, 1}, ids[4]);
  add_quad(s, p(4), p(5), p(7), p(6), {0, 0, -1}, ids[5]);
  const std::uint32_t box = add_material(s, diffuse("box", {0.9f, 0.5f, 0.1f}));
  add_box(s, glm::vec3(-0.2f, -0.3f, -0.1f) * size, glm::vec3(0.1f, -0.1f, 0.25f) * size, box);
  finish(s, "box-room", false);
  return s;
}

Scene make_uv_sphere(int segments, int rings, glm::vec3 centre, float radius) {
  Scene s;
  const std::uint32_t m = add_material(s, diffuse("sphere", {0.7f, 0.7f, 0.7f}));
  add_uv_sphere(s, segments, rings, centre, radius, m);
  finish(s, "uv-sphere", true);
  return s;
}

Scene make_arcade_hall() {
  Scene s;
  const std::uint32_t stone = add_material(s, diffuse("stone", {0.75f, 0.74f, 0.7f}));
  const std::uint32_t pillar = add_material(s, diffuse("pillar", {0.85f, 0.83f, 0.78f}));
  Material carpet = diffuse("carpet", {0.65f, 0.15f, 0.12f});
  carpet.ks = glm::vec3(0.3f);
  carpet.ns = 20.f;
  const std::uint32_t red = add_material(s, carpet);
  const float len = 100.f;
  // Floors of the nave and the aisles (one quad each), outer aisle walls, aisle roofs.
  add_quad(s, {0, 0, -12}, {len, 0, -12}, {len, 0, 12}, {0, 0, 12}, {0, 1, 0}, stone);
  for (float side : {-1.f, 1.f}) {
    add_quad(s, {0, 0, 12 * side}, {len, 0, 12 * side}, {len, 10, 12 * side}, {0, 10, 12 * side}, {0, 0, -side}, stone);
    add_quad(s, {0, 8, 6.5f * side}, {len, 8, 6.5f * side}, {len, 8, 12 * side}, {0, 8, 12 * side}, {0, -1, 0}, stone);
    // The arcade: pillars 1 x 1 every 8 units, a wall band above the openings.
    for (float x = 4.f; x < len; x += 8.f)
      add_box(s, {x - 0.5f, 0.f, 6.f * side - 0.5f}, {x + 0.5f, 6.f, 6.f * side + 0.5f}, pillar, Facing::outward,
              false);
    add_box(s, {0.f, 6.f, 6.f * side - 0.5f}, {len, 9.f, 6.f * side + 0.5f}, stone);
  }
  // End wall and the carpet (a thin box lying on the floor, bottom face left out).
  add_quad(s, {len, 0, -12}, {len, 10, -12}, {len, 10, 12}, {len, 0, 12}, {-1, 0, 0}, stone);
  add_box(s, {2.f, 0.f, -1.5f}, {98.f, 0.005f, 1.5f}, red, Facing::outward, false);
  finish(s, "arcade-hall", false);
  return s;
}

glm::vec3 hall_light() { return {40.f, 11.f, 0.5f}; }

CameraPose soup_camera_pose() {
  CameraPose pose;
  pose.position = {0.5f, 0.5f, 2.2f};
  pose.fov_y_deg = 45.f;
  return pose;
}

CameraPose hall_camera_pose() {
  CameraPose pose;
  pose.position = {1.f, 3.f, 0.7f};
  pose.forward = glm::vec3(60.f, 1.5f, -0.3f) - pose.position;
  pose.fov_y_deg = 65.f;
  pose.near = 0.01f;
  pose.far = 150.f;
  return pose;
}

Scene transformed(Scene s, float scale, glm::vec3 offset) {
  if (!(scale > 0.f) || !std::isfinite(scale))
    throw std::invalid_argument("transformed: scale must be positive and finite");
  for (glm::vec3& p : s.positions) p = scale * p + offset;
  return s;
}

}  // namespace oqbench
