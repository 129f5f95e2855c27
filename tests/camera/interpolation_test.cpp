// The building blocks of keyframed paths: PCHIP for scalars and the centripetal Catmull-Rom curve.
#include "renderer/camera/centripetal_spline.hpp"
#include "renderer/camera/monotone_cubic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace oqbench {
namespace {

TEST(MonotoneCubic, ExactAtKnotsAndClampedOutside) {
  const MonotoneCubic f({0.0, 1.0, 3.0, 4.0}, {10.0, 20.0, 15.0, 15.0});
  EXPECT_EQ(f(0.0), 10.0);
  EXPECT_EQ(f(1.0), 20.0);
  EXPECT_EQ(f(3.0), 15.0);
  EXPECT_EQ(f(4.0), 15.0);
  EXPECT_EQ(f(-1.0), 10.0);
  EXPECT_EQ(f(9.0), 15.0);
}

TEST(MonotoneCubic, NeverLeavesTheRangeOfNeighbouringValues) {
  const std::vector<double> x{0, 1, 1.2, 5, 6}, y{60, 90, 90, 30, 31};
  const MonotoneCubic f(x, y);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double lo = std::min(y[i], y[i + 1]), hi = std::max(y[i], y[i + 1]);
    double prev = y[i];
    for (int k = 1; k <= 100; ++k) {
      const double v = f(x[i] + (x[i + 1] - x[i]) * k / 100.0);
      EXPECT_GE(v, lo - 1e-12);
      EXPECT_LE(v, hi + 1e-12);
      if (y[i + 1] >= y[i])
        EXPECT_GE(v, prev - 1e-12);
      else
        EXPECT_LE(v, prev + 1e-12);
      prev = v;
    }
  }
}

TEST(MonotoneCubic, IsC1AtInteriorKnots) {
  const MonotoneCubic f({0.0, 1.0, 3.0, 3.5}, {0.0, 1.0, 5.0, 5.2});
  const double h = 1e-6;
  for (double k : {1.0, 3.0}) {
    const double left = (f(k) - f(k - h)) / h, right = (f(k + h) - f(k)) / h;
    EXPECT_NEAR(left, right, 1e-4) << "at " << k;
    EXPECT_GT(left, 0.0);
  }
}

TEST(CentripetalSpline, PassesThroughEveryPoint) {
  const std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {5, 2, 1}, {5, 2, 1.01}};
  const CentripetalSpline s(p);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(s(s.knot(i)), p[i]) << i;
  EXPECT_EQ(s(-10.0), p.front());
  EXPECT_EQ(s(1e9), p.back());
}

TEST(CentripetalSpline, StaysOnAStraightLine) {
  const CentripetalSpline s({{0, 0, 0}, {1, 1, 1}, {4, 4, 4}, {4.5, 4.5, 4.5}});
  for (double t = 0; t <= s.knot(3); t += 0.01) {
    const glm::dvec3 q = s(t);
    EXPECT_NEAR(q.x, q.y, 1e-12);
    EXPECT_NEAR(q.y, q.z, 1e-12);
    EXPECT_GE(q.x, -1e-12);
    EXPECT_LE(q.x, 4.5 + 1e-12);
  }
}

TEST(CentripetalSpline, IsC1InItsParameter) {
  const CentripetalSpline s({{0, 0, 0}, {1, 0, 0}, {1, 3, 0}, {-2, 3, 2}});
  const double h = 1e-6;
  for (std::size_t i = 1; i < 3; ++i) {
    const double k = s.knot(i);
    const glm::dvec3 left = (s(k) - s(k - h)) / h, right = (s(k + h) - s(k)) / h;
    EXPECT_NEAR(glm::length(left - right), 0.0, 1e-4 * glm::length(left)) << "at knot " << i;
  }
}

TEST(CentripetalSpline, RepeatedPointsAreHarmless) {
  const CentripetalSpline s({{1, 1, 1}, {1, 1, 1}, {2, 1, 1}});
  for (double t = 0; t <= s.knot(2); t += s.knot(2) / 50) {
    const glm::dvec3 q = s(t);
    EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z));
  }
  const CentripetalSpline single({{3, 4, 5}});
  EXPECT_EQ(single(0.0), glm::dvec3(3, 4, 5));
}

// Knot intervals are |P[i+1] - P[i]|^0.5 (centripetal), not 1 (uniform) nor the distance (chordal).
TEST(CentripetalSpline, KnotIntervalsAreSquareRootsOfTheChords) {
  const std::vector<glm::dvec3> p{{0, 0, 0}, {4, 0, 0}, {4, 9, 0}, {4, 9, 0.25}, {0, 9, 3}};
  const CentripetalSpline s(p);
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    EXPECT_NEAR(s.knot(i + 1) - s.knot(i), std::sqrt(glm::length(p[i + 1] - p[i])), 1e-12) << i;
}

// What centripetal spacing buys: between two keyframes 0.5 apart after and before steps of 10, the
// uniform Catmull-Rom curve of these points swings 1.25 beyond them (tangents (P2 - P0) / 2: y(t)
// = 10 + 5 t (1 - t), 2.5 times their distance; a camera would leave the corridor); the
// centripetal one stays within a fraction of that distance (measured: 0.102).
TEST(CentripetalSpline, NoLoopBetweenCloseKeyframes) {
  const std::vector<glm::dvec3> p{{0, 0, 0}, {0, 10, 0}, {0.5, 10, 0}, {0.5, 0, 0}};
  const CentripetalSpline s(p);
  double worst = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const glm::dvec3 q = s(s.knot(1) + (s.knot(2) - s.knot(1)) * k / 200.0);
    worst = std::max(worst, q.y - 10.0);  // how far beyond the line through the two close points
    EXPECT_GE(q.x, -1e-9);
    EXPECT_LE(q.x, 0.5 + 1e-9);
  }
  EXPECT_LE(worst, 0.15);
}

}  // namespace
}  // namespace oqbench
