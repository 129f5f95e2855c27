#pragma once
// The run: load the scene, build every method once, then for each frame of the camera path cast
// each requested ray type with each method on the same rays, compare with the ground truth, and
// append the rows to frames.csv (flushed frame by frame). run.json is written at the start and
// rewritten at the end (or when the run is interrupted or fails). Its parts, in bench/run/:
//   run_setup      what the run casts: scene, camera path, resolutions, ray plan, tracer parameters
//   memory_check   the estimate against the memory available, before anything is written
//   run_methods    the methods built, the validating truth and the setup tracer
//   frame_loop     frame by frame: the shared rays, truth, every method's rows, frames.csv
//   method_rows    one method's rows of a frame
//   ground_truth   truth's answers and images for a camera pose, and the run's reference
//   row_scoring    a row against truth and the reference
//   image_files    the images' names and files
//   run_totals     the per-(method, ray type, bounce) sums for run.json's summary and stdout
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
  // How the config was given, for run.json's "invocation" (what --resume reads back).
  std::string config_file;             // "" for the embedded default
  std::vector<std::string> overrides;  // --set
  std::string scenes_dir;              // --scenes
  // A resumed run (bench/run_resume.hpp): frames [0, resume_frames) are in out_dir's frames.csv
  // already; they are replayed untimed through the methods that keep state, then the run goes on.
  int resume_frames = 0;
  std::string resume_previous;  // the run.json it resumes (its "config" and "scene" must not change)
};

struct RunResult {
  std::filesystem::path out_dir;
  int frames_done = 0;
  int frames_planned = 0;
  bool interrupted = false;
  int frames_resumed = 0;  // of frames_done, those an earlier run had written
};

RunResult run_benchmark(const BenchConfig& config, const RunOptions& options);

// results/runs/<UTC time>-<name> below the current directory.
std::filesystem::path default_out_dir(const std::string& config_name);

}  // namespace oqbench
