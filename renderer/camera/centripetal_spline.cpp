#include "renderer/camera/centripetal_spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace oqbench {

CentripetalSpline::CentripetalSpline(std::vector<glm::dvec3> points) {
  if (points.empty()) throw std::invalid_argument("CentripetalSpline: no points");
  const std::size_t n = points.size();
  std::vector<double> step(n > 1 ? n - 1 : 0);
  double largest = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    step[i] = std::sqrt(glm::length(points[i + 1] - points[i]));
    largest = std::max(largest, step[i]);
  }
  // Floor for repeated points: small against the other intervals, never zero.
  const double floor = largest > 0.0 ? 1e-6 * largest : 1.0;
  p_.reserve(n + 2);
  s_.reserve(n + 2);
  const glm::dvec3 first_phantom = n > 1 ? 2.0 * points[0] - points[1] : points[0];
  const glm::dvec3 last_phantom = n > 1 ? 2.0 * points[n - 1] - points[n - 2] : points[0];
  const double first_step = n > 1 ? std::max(step.front(), floor) : floor;
  const double last_step = n > 1 ? std::max(step.back(), floor) : floor;
  p_.push_back(first_phantom);
  s_.push_back(-first_step);
  for (std::size_t i = 0; i < n; ++i) {
    p_.push_back(points[i]);
    s_.push_back(i == 0 ? 0.0 : s_.back() + std::max(step[i - 1], floor));
  }
  p_.push_back(last_phantom);
  s_.push_back(s_.back() + last_step);
}

glm::dvec3 CentripetalSpline::operator()(double s) const {
  const std::size_t n = p_.size() - 2;
  if (n == 1 || s <= s_[1]) return p_[1];
  if (s >= s_[n]) return p_[n];
  // Segment k spans knots k..k+1 (indices into p_/s_, 1 <= k < n).
  const std::size_t k = std::size_t(std::upper_bound(s_.begin() + 1, s_.begin() + long(n) + 1, s) - s_.begin()) - 1;
  if (s == s_[k]) return p_[k];
  const double t0 = s_[k - 1], t1 = s_[k], t2 = s_[k + 1], t3 = s_[k + 2];
  const glm::dvec3 &p0 = p_[k - 1], &p1 = p_[k], &p2 = p_[k + 1], &p3 = p_[k + 2];
  const glm::dvec3 a1 = ((t1 - s) * p0 + (s - t0) * p1) / (t1 - t0);
  const glm::dvec3 a2 = ((t2 - s) * p1 + (s - t1) * p2) / (t2 - t1);
  const glm::dvec3 a3 = ((t3 - s) * p2 + (s - t2) * p3) / (t3 - t2);
  const glm::dvec3 b1 = ((t2 - s) * a1 + (s - t0) * a2) / (t2 - t0);
  const glm::dvec3 b2 = ((t3 - s) * a2 + (s - t1) * a3) / (t3 - t1);
  return ((t2 - s) * b1 + (s - t1) * b2) / (t2 - t1);
}

}  // namespace oqbench
