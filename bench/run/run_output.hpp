#pragma once
// A run's output folder: frames.csv (appended and flushed frame by frame), run.json (rewritten at
// the start, after the methods are built, after every frame, at the end, and when the run fails)
// and the totals of its rows. A resumed run checks that its config and scene are the previous
// run's and keeps that run's frames (bench/run_resume.hpp).
#include "bench/config.hpp"
#include "bench/csv_writer.hpp"
#include "bench/frame_row.hpp"
#include "bench/run/memory_check.hpp"
#include "bench/run/run_benchmark.hpp"
#include "bench/run/run_methods.hpp"
#include "bench/run/run_setup.hpp"
#include "bench/run/run_totals.hpp"
#include "bench/run_metadata.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace oqbench {

class RunOutput {
 public:
  // Creates `dir`, writes run.json (status "running") and opens frames.csv.
  RunOutput(std::filesystem::path dir, const BenchConfig& config, const RunOptions& options, const RunSetup& setup,
            const MemoryCheck& memory);

  const std::filesystem::path& dir() const { return dir_; }
  RunMetadata& meta() { return meta_; }
  const RunTotals& totals() const { return totals_; }
  // Frames an earlier run wrote that this one keeps (options.resume_frames).
  int kept_frames() const { return kept_; }

  // One frame's rows into the totals and frames.csv (flushed).
  void write_rows(const std::vector<FrameRow>& rows);
  // run.json after a frame: status "running" with frames_done current (so that a killed run says
  // how far it got) and the methods' memory.
  void frame_done(int frames_done, int frames_planned, const RunMethods& methods);
  // run.json's final status ("complete" or "interrupted"), memory and summary.
  void finish(bool interrupted, int frames_done, int frames_planned, const RunMethods& methods);
  // Status "failed" with the error.
  void fail(const std::string& error, int frames_done, int frames_planned);
  void write_json() const;

 private:
  // run.json's memory: each method's (GPU bytes) and the process's peak RSS.
  void record_memory(const RunMethods& methods);

  std::filesystem::path dir_;
  RunMetadata meta_;
  RunTotals totals_;
  int kept_ = 0;
  std::optional<CsvWriter> csv_;
};

}  // namespace oqbench
