#pragma once
// The table a run prints on stdout at its end: per method, ray type and bounce, frames, cast time
// per frame, MRays/s and the minimum agreement; then each Embree packet width this device emulates,
// as `oqtools summarize` labels it.
#include "bench/run/run_methods.hpp"
#include "bench/run/run_totals.hpp"

#include <filesystem>
#include <vector>

namespace oqbench {

void print_summary(const RunTotals& totals, const std::vector<MethodState>& methods, const std::filesystem::path& csv);

}  // namespace oqbench
