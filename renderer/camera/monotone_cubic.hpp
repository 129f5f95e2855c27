#pragma once
// Shape-preserving piecewise cubic Hermite interpolation (PCHIP: Fritsch-Carlson conditions with the
// weighted harmonic-mean tangents of Fritsch & Butland). C1, exact at the knots, and between two
// knots it never leaves the range of their values: an interpolated fov or near plane cannot
// overshoot, and an interpolated increasing parameter stays increasing.
#include <vector>

namespace oqbench {

class MonotoneCubic {
 public:
  // knots strictly increasing, values.size() == knots.size() >= 1 (std::invalid_argument otherwise).
  MonotoneCubic(std::vector<double> knots, std::vector<double> values);

  // Clamped to the first/last value outside [knots.front(), knots.back()]; exact at a knot.
  double operator()(double x) const;

 private:
  std::vector<double> x_, y_, m_;  // knots, values, tangents dy/dx
};

}  // namespace oqbench
