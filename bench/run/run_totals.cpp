#include "bench/run/run_totals.hpp"

#include <algorithm>

namespace oqbench {

void Totals::add(std::uint64_t row_rays, double row_cast_ms, std::optional<double> agreement) {
  rays += row_rays;
  cast_ms += row_cast_ms;
  frames += 1;
  if (!agreement) return;
  validated = true;
  min_agreement = std::min(min_agreement, *agreement);
}

void RunTotals::add(const FrameRow& r) {
  totals_[TotalsKey{r.method, r.ray_type, r.bounce}].add(r.rays, r.cast_ms, r.agreement());
}

void RunTotals::add(const KeptRow& r) {
  totals_[TotalsKey{r.method, r.ray_type, r.bounce}].add(r.rays, r.cast_ms, r.agreement);
}

}  // namespace oqbench
