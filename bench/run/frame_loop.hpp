#pragma once
// The frames of a run, in order: for each, the shared rays (the setup tracer's, untimed), the
// ground truth of its pose, every method's rows, the truth's images, then the rows to frames.csv
// and run.json brought up to date. The frames an earlier run wrote (resume) are replayed untimed
// through the methods that keep state, exactly as the first time; a stop request ends the loop
// after the frame it came in.
#include "bench/config.hpp"
#include "bench/progress.hpp"
#include "bench/run/ground_truth.hpp"
#include "bench/run/image_files.hpp"
#include "bench/run/method_rows.hpp"
#include "bench/run/run_benchmark.hpp"
#include "bench/run/run_methods.hpp"
#include "bench/run/run_output.hpp"
#include "bench/run/run_setup.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <vector>

namespace oqbench {

class FrameLoop {
 public:
  // `truth`: null without validation. All must outlive the loop.
  FrameLoop(const BenchConfig& config, const RunOptions& options, const RunSetup& setup, const WhittedTracer& tracer,
            RunMethods& methods, GroundTruth* truth, RunOutput& output);

  // Into `result`: frames_done (current after every frame), interrupted.
  void run(RunResult& result);

 private:
  void run_frame(int frame);
  // A frame an earlier run wrote: cast again, untimed and unwritten, by the methods that keep
  // state across frames.
  void replay_frame(int frame);
  bool writes_images(int frame) const;

  const RunOptions& options_;
  const RunSetup& setup_;
  const WhittedTracer& tracer_;
  RunMethods& methods_;
  GroundTruth* truth_;
  RunOutput& output_;
  bool images_ = false;                  // run.images
  std::vector<long long> image_frames_;  // run.image_frames counted from the start
  Progress progress_;
  ImageFiles image_files_;
  MethodRows rows_;
};

}  // namespace oqbench
