#pragma once
// A known delay, for the test of the timing verdicts (docs/performance-tracking.md): with
// OQBENCH_SLOWDOWN=METHOD:FRACTION in the environment, each ray set METHOD casts is followed by a
// busy wait of FRACTION times the time its cast took, counted in the set's cast time, as a change
// that made the method's casting slower by that fraction would be. The wait is on the CPU whatever
// the method's clock, so a GL-timed row gains the same fraction of its GPU time. Without the
// variable (or with one that does not parse: FRACTION must be in (0, 10]) it is one comparison.
#include <string_view>

namespace oqbench {

// The fraction `method`'s casting is slowed by: 0 when the variable is not set or names another.
double slowdown_fraction(std::string_view method);

// Busy-waits `ms` milliseconds and returns the milliseconds it waited (at least `ms`).
double busy_wait_ms(double ms);

}  // namespace oqbench
