#pragma once
// The columns of frames.csv, in order. Names are stable: scripts rely on them (docs/output.md).
#include <string>
#include <vector>

namespace oqbench {

// Names of FrameStats::pass_ms keys; column "pass_<name>_ms".
const std::vector<std::string>& pass_names();
// Names of FrameStats::counters keys; column "<name>".
const std::vector<std::string>& counter_names();
// Every column of frames.csv.
const std::vector<std::string>& csv_columns();

}  // namespace oqbench
