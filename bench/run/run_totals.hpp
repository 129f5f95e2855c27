#pragma once
// The sums of a run's rows by method, ray type and bounce: run.json's "summary" and the table
// printed at the end. A resumed run starts from the rows its earlier frames wrote.
#include "bench/frame_row.hpp"
#include "bench/run_resume.hpp"

#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace oqbench {

struct TotalsKey {
  std::string method, ray_type;
  int bounce = 0;
  auto operator<=>(const TotalsKey&) const = default;
};

struct Totals {
  std::uint64_t rays = 0;
  double cast_ms = 0.0;
  double min_agreement = 1.0;
  bool validated = false;  // some row had an agreement
  int frames = 0;

  // One frame's row (its agreement: shadow_agreement of shadow rows, else hit_agreement).
  void add(std::uint64_t row_rays, double row_cast_ms, std::optional<double> agreement);
};

class RunTotals {
 public:
  void add(const FrameRow& row);
  void add(const KeptRow& row);  // a row an earlier run wrote (resume)
  // By method, then ray type, then bounce.
  const std::map<TotalsKey, Totals>& by_key() const { return totals_; }

 private:
  std::map<TotalsKey, Totals> totals_;
};

}  // namespace oqbench
