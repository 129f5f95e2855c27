// The double-precision kernels of the ground truth in isolation.
#include "reference/watertight.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace oqbench::truth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Watertight, DiffOfProductsHasTheExactSign) {
  const double a = 1.0 + 0x1p-27, b = 1.0 - 0x1p-27;  // a*b = 1 - 2^-54 rounds to 1
  EXPECT_EQ(a * b - 1.0 * 1.0, 0.0);
  EXPECT_EQ(diff_of_products(a, b, 1.0, 1.0), -0x1p-54);
  EXPECT_EQ(diff_of_products(3.0, 5.0, 5.0, 3.0), 0.0);
}

TEST(Watertight, BoxSlabsWithZeroDirectionComponents) {
  const glm::vec3 lo(0.f), hi(1.f);
  double t = 0;
  // Parallel to x, inside the y and z slabs, origin on the y = 0 face plane (0 * inf = NaN).
  EXPECT_TRUE(intersect_box(PreparedRay({-1, 0, 0.5}, {1, 0, 0}), lo, hi, 0, kInf, t));
  EXPECT_DOUBLE_EQ(t, 1.0);
  EXPECT_TRUE(intersect_box(PreparedRay({-1, 1, 1}, {1, -0.0, 0}), lo, hi, 0, kInf, t));  // on an edge line, -0
  // Outside a slab it runs parallel to: a miss, even with an unbounded interval.
  EXPECT_FALSE(intersect_box(PreparedRay({-1, -0.5, 0.5}, {1, 0, 0}), lo, hi, 0, kInf, t));
  EXPECT_FALSE(intersect_box(PreparedRay({-1, 1.5, 0.5}, {1, -0.0, 0}), lo, hi, 0, kInf, t));
  // Interval limits.
  EXPECT_FALSE(intersect_box(PreparedRay({-1, 0.5, 0.5}, {1, 0, 0}), lo, hi, 0, 0.5, t));
  EXPECT_FALSE(intersect_box(PreparedRay({-1, 0.5, 0.5}, {1, 0, 0}), lo, hi, 2.5, kInf, t));
  EXPECT_TRUE(intersect_box(PreparedRay({0.5, 0.5, 0.5}, {0, 0, -1}), lo, hi, 0, kInf, t));  // from inside
  EXPECT_EQ(t, 0.0);
  // A flat box (zero extent in z) hit face-on.
  EXPECT_TRUE(
      intersect_box(PreparedRay({0.5, 0.5, 2}, {0, 0, -1}), glm::vec3(0, 0, 1), glm::vec3(1, 1, 1), 0, kInf, t));
  EXPECT_DOUBLE_EQ(t, 1.0);
}

TEST(Watertight, BoxTestIsConservativeForGrazingRays) {
  // Rays that touch the box only at its corner (x = y = 1) from many directions.
  const glm::vec3 lo(0.f), hi(1.f);
  int missed = 0;
  for (int i = 1; i < 1000; ++i) {
    const double a = 0.001 * i * 1.5707963267948966;
    const glm::dvec3 target(1.0, 1.0, 0.5);
    const glm::dvec3 dir(std::cos(a), std::sin(a), 0.0);
    const glm::dvec3 org = target - 3.7 * dir;
    double t;
    // The exact ray hits the closed box at the corner edge; rounding must not lose it.
    if (!intersect_box(PreparedRay(org, dir), lo, hi, 0, kInf, t)) ++missed;
  }
  EXPECT_EQ(missed, 0);
}

TEST(Watertight, NoRayFallsThroughASharedEdge) {
  // Two triangles on either side of the edge (0,0,0)-(1,1,0.3), rays from an origin off the axes.
  const glm::dvec3 p0(0, 0, 0), p1(1, 1, 0.3), pa(1, 0, 0.1), pb(0, 1, 0.2);
  const glm::dvec3 org(0.123, 0.77, 5.0);
  // Points of the edge pushed across it (in the plane z = 0 direction (1,-1,0)) by multiples of
  // 2^-52, ulps of the coordinates there.
  int missed = 0;
  for (int i = -200; i <= 200; ++i) {
    const glm::dvec3 p = p0 + 0.37 * (p1 - p0) + double(i) * 0x1p-52 * glm::dvec3(1, -1, 0);
    const PreparedRay r(org, p - org);
    TriangleHit h1, h2;
    const bool a = intersect_triangle(r, p0, p1, pa, 0, kInf, h1);
    const bool b = intersect_triangle(r, p1, p0, pb, 0, kInf, h2);
    missed += (a || b) ? 0 : 1;
  }
  EXPECT_EQ(missed, 0);
  // And through the shared vertex p1 of a fan of triangles around it.
  const glm::dvec3 ring[6] = {{2, 1, 0.3}, {1.5, 2, 0.3}, {0.5, 2, 0.3}, {0, 1, 0.3}, {0.5, 0, 0.3}, {1.5, 0, 0.3}};
  int fan_hits = 0;
  const PreparedRay through_vertex(org, p1 - org);
  for (int k = 0; k < 6; ++k) {
    TriangleHit h;
    fan_hits += intersect_triangle(through_vertex, p1, ring[k], ring[(k + 1) % 6], 0, kInf, h) ? 1 : 0;
  }
  EXPECT_GE(fan_hits, 1);
}

TEST(Watertight, TriangleHitValues) {
  const PreparedRay r({0.25, 0.5, 2}, {0, 0, -2});
  TriangleHit h;
  ASSERT_TRUE(intersect_triangle(r, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0, kInf, h));
  EXPECT_DOUBLE_EQ(h.t, 1.0);
  EXPECT_DOUBLE_EQ(h.u, 0.25);
  EXPECT_DOUBLE_EQ(h.v, 0.5);
  ASSERT_TRUE(intersect_triangle(r, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, 0, kInf, h));  // other winding
  EXPECT_DOUBLE_EQ(h.u, 0.5);
  EXPECT_DOUBLE_EQ(h.v, 0.25);
  EXPECT_FALSE(intersect_triangle(r, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1.0, kInf, h));  // open interval
  EXPECT_FALSE(intersect_triangle(r, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0, 1.0, h));
  EXPECT_FALSE(intersect_triangle(r, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, 0, kInf, h));  // degenerate
  EXPECT_FALSE(intersect_triangle(r, {0, 0, 0}, {1, 0, 2}, {0, 1, 1}, 0, kInf, h) && h.t <= 0.0);
  // Edge-on: the ray lies in the triangle's plane.
  EXPECT_FALSE(intersect_triangle(PreparedRay({-1, 0.2, 0}, {1, 0, 0}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0, kInf, h));
  // A zero direction hits nothing.
  EXPECT_FALSE(PreparedRay({0, 0, 0}, {0, 0, 0}).valid);
}

}  // namespace
}  // namespace oqbench::truth
