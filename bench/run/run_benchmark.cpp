#include "bench/run/run_benchmark.hpp"

#include "bench/run/frame_loop.hpp"
#include "bench/run/ground_truth.hpp"
#include "bench/run/memory_check.hpp"
#include "bench/run/run_methods.hpp"
#include "bench/run/run_output.hpp"
#include "bench/run/run_setup.hpp"
#include "bench/run/run_summary.hpp"
#include "bench/scene_source.hpp"
#include "renderer/core/stopwatch.hpp"

#include <fmt/format.h>

#include <ctime>
#include <optional>

namespace oqbench {

namespace fs = std::filesystem;

namespace {

// The scene, with its statistics printed unless `quiet`, then what the run casts.
RunSetup set_up(const BenchConfig& config, bool quiet) {
  const Stopwatch t_load;
  SceneStats stats;
  Scene scene = load_scene(config.scene, &stats);
  const double load_ms = t_load.ms();
  if (!quiet) {
    fmt::print(
        "scene {}: {} triangles ({} degenerate), {} materials, bounds ({:.4g}, {:.4g}, {:.4g}) - ({:.4g}, {:.4g}, "
        "{:.4g}), loaded in {:.0f} ms\n",
        scene.name, stats.triangles, stats.degenerate_triangles, stats.materials, stats.bounds.lo.x, stats.bounds.lo.y,
        stats.bounds.lo.z, stats.bounds.hi.x, stats.bounds.hi.y, stats.bounds.hi.z, load_ms);
    for (const auto& w : scene.warnings) fmt::print(stderr, "warning: {}\n", w);
  }
  RunSetup setup = make_run_setup(config, std::move(scene), stats);
  for (const auto& w : setup.plan.warnings) fmt::print(stderr, "warning: {}\n", w);
  return setup;
}

// One run: set up (the scene, what it casts, its memory), open the output, build the methods, then
// the frames and run.json's end.
class BenchmarkRun {
 public:
  BenchmarkRun(const BenchConfig& config, const RunOptions& options)
      : config_(config),
        options_(options),
        setup_(set_up(config, options.quiet)),
        memory_(check_run_memory(config, setup_)),
        tracer_(setup_.scene, setup_.optics, setup_.light, setup_.tracer) {
    if (setup_.reference) reference_tracer_.emplace(setup_.scene, setup_.optics, setup_.light, *setup_.reference);
  }

  RunResult run() {
    RunResult result;
    result.frames_planned = setup_.frames();
    RunOutput output(options_.out_dir.empty() ? default_out_dir(config_.name) : options_.out_dir, config_, options_,
                     setup_, memory_);
    result.out_dir = output.dir();
    result.frames_done = result.frames_resumed = output.kept_frames();
    // From here on a failure is recorded in run.json ("failed", with the error) before it
    // propagates: the frames already written stay, and a reader can tell a failed run from a
    // running one.
    try {
      RunMethods methods(config_, setup_.scene, setup_.plan, output.meta());
      output.write_json();
      std::optional<GroundTruth> truth;
      if (methods.truth())
        truth.emplace(*methods.truth(), setup_, tracer_, reference_tracer_ ? &*reference_tracer_ : nullptr);
      FrameLoop(config_, options_, setup_, tracer_, methods, truth ? &*truth : nullptr, output).run(result);
      output.finish(result.interrupted, result.frames_done, result.frames_planned, methods);
      if (!options_.quiet) print_summary(output.totals(), methods.methods(), output.dir() / "frames.csv");
    } catch (const std::exception& e) {
      output.fail(e.what(), result.frames_done, result.frames_planned);
      throw;
    }
    return result;
  }

 private:
  const BenchConfig& config_;
  const RunOptions& options_;
  const RunSetup setup_;
  const MemoryCheck memory_;
  const WhittedTracer tracer_;
  std::optional<WhittedTracer> reference_tracer_;
};

}  // namespace

fs::path default_out_dir(const std::string& config_name) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  return fs::path("results") / "runs" / (std::string(stamp) + "-" + config_name);
}

RunResult run_benchmark(const BenchConfig& config, const RunOptions& options) {
  return BenchmarkRun(config, options).run();
}

}  // namespace oqbench
