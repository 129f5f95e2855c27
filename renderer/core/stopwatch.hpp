#pragma once
// Wall-clock milliseconds since a start point (steady clock): the one timer of the CPU-side
// measurements (cast times of the CPU tracers, BVH builds, merge and query-wait times, wall_ms).
#include <chrono>

namespace oqbench {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
  void restart() { start_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace oqbench
