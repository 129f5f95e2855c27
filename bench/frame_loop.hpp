#pragma once
// The run: load the scene, build every method once, then for each frame of the camera path cast
// each requested ray type with each method on the same rays, compare with the ground truth, and
// append the rows to frames.csv (flushed frame by frame). run.json is written at the start and
// rewritten at the end (or when the run is interrupted or fails).
#include "bench/config.hpp"

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace oqbench {

struct RunOptions {
  std::filesystem::path out_dir;            // empty: results/runs/<UTC time>-<config name>
  std::vector<std::string> command_line;    // for run.json
  bool progress = true;                     // progress line (only if stderr is a terminal)
  bool quiet = false;                       // no scene statistics / summary on stdout
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT) to stop after the current frame
};

struct RunResult {
  std::filesystem::path out_dir;
  int frames_done = 0;
  int frames_planned = 0;
  bool interrupted = false;
};

RunResult run_benchmark(const BenchConfig& config, const RunOptions& options);

// results/runs/<UTC time>-<name> below the current directory.
std::filesystem::path default_out_dir(const std::string& config_name);

}  // namespace oqbench
