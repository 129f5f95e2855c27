#include "renderer/camera/monotone_cubic.hpp"

#include <algorithm>
#include <stdexcept>

namespace oqbench {

MonotoneCubic::MonotoneCubic(std::vector<double> knots, std::vector<double> values)
    : x_(std::move(knots)), y_(std::move(values)), m_(x_.size(), 0.0) {
  if (x_.empty() || x_.size() != y_.size())
    throw std::invalid_argument("MonotoneCubic: knots and values differ in size");
  for (std::size_t i = 1; i < x_.size(); ++i)
    if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("MonotoneCubic: knots must increase strictly");
  const std::size_t n = x_.size();
  if (n < 2) return;
  std::vector<double> h(n - 1), d(n - 1);  // interval widths and secant slopes
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x_[i + 1] - x_[i];
    d[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  // End tangents: the secant (alpha = 1, inside the Fritsch-Carlson region).
  m_[0] = d[0];
  m_[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0.0) {
      m_[i] = 0.0;  // a local extremum of the data: flat, so no overshoot
    } else {
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      m_[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
}

double MonotoneCubic::operator()(double x) const {
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const std::size_t i = std::size_t(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  if (x == x_[i]) return y_[i];
  const double h = x_[i + 1] - x_[i];
  const double s = (x - x_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * y_[i] + h10 * h * m_[i] + h01 * y_[i + 1] + h11 * h * m_[i + 1];
}

}  // namespace oqbench
