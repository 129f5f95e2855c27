// The procedural test scenes: counts, bounds, normals, materials, closedness, determinism.
#include "renderer/scene/test_scenes.hpp"

#include "scene/scene_checks.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(TestScenes, GridHasItsTrianglesOnThePlaneAndBoxesAbove) {
  const Scene s = make_grid_scene(8);
  EXPECT_EQ(s.name, "grid");
  EXPECT_EQ(s.source, "builtin:grid");
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_EQ(s.triangle_count(), 2u * 8 * 8 + 30);
  EXPECT_GE(s.materials.size(), 2u);
  const SceneStats st = s.stats();
  EXPECT_EQ(st.degenerate_triangles, 0u);
  EXPECT_EQ(st.bounds.lo, glm::vec3(-1.f, 0.f, -1.f));
  EXPECT_EQ(st.bounds.hi.x, 1.f);
  EXPECT_EQ(st.bounds.hi.z, 1.f);
  EXPECT_GT(st.bounds.hi.y, 0.f);
  EXPECT_LT(test::max_normal_error(s), 1e-6f);
  // The grid's triangles lie on y = 0 and face up; every stored normal agrees with the winding.
  for (std::size_t t = 0; t < 2u * 64; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.corner(t, k).y, 0.f);
  for (std::size_t t = 0; t < s.triangle_count(); ++t) {
    const glm::vec3 g = glm::normalize(s.geometric_normal(t));
    if (t < 2u * 64) {
      EXPECT_GT(g.y, 0.999f);
    }
    EXPECT_GT(glm::dot(g, s.normals[3 * t]), 0.999f) << "triangle " << t;
  }
  // From above, a ray onto a box top hits the box; one onto open floor hits the grid.
  const Hit on_box = test::brute_force_closest(s, {-0.45f, 2.f, -0.25f}, {0.f, -1.f, 0.f});
  ASSERT_TRUE(on_box.hit());
  EXPECT_GE(on_box.prim, 2u * 64);
  EXPECT_NEAR(on_box.t, 1.5f, 1e-5f);
  const Hit on_floor = test::brute_force_closest(s, {-0.9f, 2.f, 0.9f}, {0.f, -1.f, 0.f});
  ASSERT_TRUE(on_floor.hit());
  EXPECT_LT(on_floor.prim, 2u * 64);
}

TEST(TestScenes, GridOfOneCell) { EXPECT_EQ(make_grid_scene(1).triangle_count(), 32u); }

TEST(TestScenes, RandomSoupIsDeterministicAndInsideTheUnitCube) {
  const Scene a = make_random_soup(1000, 42), b = make_random_soup(1000, 42), c = make_random_soup(1000, 43);
  ASSERT_TRUE(test::well_formed(a));
  EXPECT_EQ(a.triangle_count(), 1000u);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_NE(a.positions, c.positions);
  EXPECT_EQ(a.source, "builtin:random-soup");
  const SceneStats st = a.stats();
  EXPECT_EQ(st.degenerate_triangles, 0u);
  EXPECT_TRUE(Bounds({glm::vec3(0.f), glm::vec3(1.f)}).contains(st.bounds));
  EXPECT_LT(test::max_normal_error(a), 1e-6f);
}

TEST(TestScenes, RandomSoupHasExactlyTheDegenerateTrianglesAskedFor) {
  for (float f : {0.1f, 0.3f, 0.7f, 1.f}) {
    const Scene s = make_random_soup(1000, 7, f);
    EXPECT_EQ(s.stats().degenerate_triangles, std::size_t(std::lround(1000 * f))) << f;
    // Degenerate triangles still get unit normals (the fallback).
    EXPECT_LT(test::max_normal_error(s), 1e-6f);
  }
  // Both kinds are there: repeated corners and three distinct collinear corners.
  const Scene s = make_random_soup(100, 3, 0.5f);
  int repeated = 0, collinear = 0;
  for (std::size_t t = 0; t < s.triangle_count(); ++t) {
    const glm::vec3 p0 = s.corner(t, 0), p1 = s.corner(t, 1), p2 = s.corner(t, 2);
    if (!is_degenerate(p0, p1, p2)) continue;
    if (p0 == p1 || p1 == p2 || p0 == p2)
      ++repeated;
    else
      ++collinear;
  }
  EXPECT_EQ(repeated, 25);
  EXPECT_EQ(collinear, 25);
}

TEST(TestScenes, BoxRoomIsClosedWithInwardWalls) {
  const Scene s = make_box_room(4.f);
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_EQ(s.triangle_count(), 24u);
  EXPECT_EQ(s.source, "builtin:box-room");
  EXPECT_EQ(s.stats().bounds.lo, glm::vec3(-2.f));
  EXPECT_EQ(s.stats().bounds.hi, glm::vec3(2.f));
  EXPECT_EQ(test::open_edges(s, 0, 12), 0u);   // the walls
  EXPECT_EQ(test::open_edges(s, 12, 24), 0u);  // the box
  for (std::size_t t = 0; t < 12; ++t) {
    const glm::vec3 centroid = (s.corner(t, 0) + s.corner(t, 1) + s.corner(t, 2)) / 3.f;
    EXPECT_LT(glm::dot(s.normals[3 * t], centroid), 0.f) << "wall triangle " << t << " faces out";
  }
  // Axis-parallel rays from the centre hit a wall (or the box) in every direction.
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.f, 1.f}) {
      glm::vec3 d(0.f);
      d[axis] = sign;
      const Hit h = test::brute_force_closest(s, glm::vec3(0.f), d);
      ASSERT_TRUE(h.hit()) << axis << " " << sign;
      EXPECT_LE(h.t, 2.f + 1e-6f);
    }
}

TEST(TestScenes, UvSphereIsClosedSmoothAndRound) {
  const glm::vec3 c(1.f, 2.f, 3.f);
  const Scene s = make_uv_sphere(16, 8, c, 0.5f);
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_EQ(s.triangle_count(), 2u * 16 * 7);
  EXPECT_TRUE(s.has_vertex_normals);
  EXPECT_EQ(test::open_edges(s, 0, s.triangle_count()), 0u);
  EXPECT_EQ(s.stats().degenerate_triangles, 0u);
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(s.positions[i] - c), 0.5f, 1e-6f);
    EXPECT_GT(glm::dot(s.normals[i], glm::normalize(s.positions[i] - c)), 0.99999f);
  }
  for (std::size_t t = 0; t < s.triangle_count(); ++t)
    EXPECT_GT(glm::dot(s.geometric_normal(t), s.normals[3 * t]), 0.f) << "triangle " << t;
  EXPECT_EQ(s.source_vertices, 16u * 7 + 2);
}

TEST(TestScenes, TransformedScalesAndMoves) {
  const Scene base = make_grid_scene(2);
  const Scene huge = transformed(base, 1e6f, glm::vec3(1e7f, 0.f, 0.f));
  EXPECT_EQ(huge.triangle_count(), base.triangle_count());
  EXPECT_EQ(huge.name, base.name);
  EXPECT_EQ(huge.normals, base.normals);
  EXPECT_EQ(huge.stats().bounds.lo, glm::vec3(9e6f, 0.f, -1e6f));
  const Scene tiny = transformed(base, 1e-6f, glm::vec3(0.f));
  EXPECT_FLOAT_EQ(tiny.stats().bounds.hi.x, 1e-6f);
  EXPECT_EQ(tiny.stats().degenerate_triangles, 0u);
  EXPECT_THROW(transformed(base, 0.f, glm::vec3(0.f)), std::invalid_argument);
}

}  // namespace
}  // namespace oqbench
