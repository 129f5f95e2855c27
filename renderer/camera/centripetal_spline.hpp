#pragma once
// Centripetal Catmull-Rom curve through a list of points (Barry-Goldman pyramidal form, knot
// intervals |P[i+1] - P[i]|^0.5). Centripetal parametrisation never forms cusps or loops inside a
// segment, so a camera does not swing through a wall between two close keyframes. The curve is C1
// in its own parameter s in [0, knot(n-1)] and passes through P[i] at s = knot(i) exactly.
// The end segments use mirrored phantom points (P[-1] = 2 P[0] - P[1]).
#include <glm/glm.hpp>

#include <vector>

namespace oqbench {

class CentripetalSpline {
 public:
  // At least one point (std::invalid_argument otherwise). Coincident neighbours get a tiny knot
  // interval, so the curve rests there instead of dividing by zero.
  explicit CentripetalSpline(std::vector<glm::dvec3> points);

  std::size_t size() const { return p_.size(); }
  // Parameter at which the curve passes through point i.
  double knot(std::size_t i) const { return s_[i + 1]; }
  // Point at parameter s, clamped to [knot(0), knot(size()-1)].
  glm::dvec3 operator()(double s) const;

 private:
  std::vector<glm::dvec3> p_;  // points with one phantom at each end
  std::vector<double> s_;      // knots, same indexing as p_
};

}  // namespace oqbench
