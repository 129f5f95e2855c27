#pragma once
// The run's memory estimate (bench/memory_estimate.hpp) against what this process may use: a run
// that cannot fit is refused with an InputError before it allocates its ray sets and BVHs or
// writes anything, unless run.memory_check = false (the estimate is made and recorded all the same).
#include "bench/config.hpp"
#include "bench/memory_estimate.hpp"
#include "bench/run/run_setup.hpp"

#include <optional>

namespace oqbench {

struct MemoryCheck {
  MemoryEstimate estimate;
  std::optional<AvailableMemory> available;  // none when it cannot be read
};

MemoryCheck check_run_memory(const BenchConfig& config, const RunSetup& setup);

}  // namespace oqbench
