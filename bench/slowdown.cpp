#include "bench/slowdown.hpp"

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <string>

namespace oqbench {

namespace {
struct Slowdown {
  std::string method;  // empty: none
  double fraction = 0.0;
};

const Slowdown& parsed() {
  static const Slowdown s = [] {
    Slowdown r;
    const char* v = std::getenv("OQBENCH_SLOWDOWN");
    if (!v) return r;
    const std::string_view text(v);
    const auto colon = text.rfind(':');
    if (colon == std::string_view::npos || colon == 0) return r;
    double f = 0.0;
    const char* first = text.data() + colon + 1;
    const char* last = text.data() + text.size();
    const auto [end, ec] = std::from_chars(first, last, f);
    if (ec != std::errc() || end != last || !(f > 0.0 && f <= 10.0)) return r;
    r.method = std::string(text.substr(0, colon));
    r.fraction = f;
    return r;
  }();
  return s;
}
}  // namespace

double slowdown_fraction(std::string_view method) {
  const Slowdown& s = parsed();
  return !s.method.empty() && s.method == method ? s.fraction : 0.0;
}

double busy_wait_ms(double ms) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto until = t0 + std::chrono::duration<double, std::milli>(ms);
  auto now = t0;
  while (now < until) now = clock::now();
  return std::chrono::duration<double, std::milli>(now - t0).count();
}

}  // namespace oqbench
