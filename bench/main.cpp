// oqbench: the command line. See README.md ("Usage", exit codes) and `oqbench --help`.
#include "bench/config.hpp"
#include "bench/embree_loop.hpp"
#include "bench/frame_loop.hpp"
#include "bench/method_registry.hpp"
#include "bench/run_resume.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "oqbench - ray casting with occlusion queries in the OpenGL pipeline (the OQ method) against\n"
      "Embree packet tracers and a double-precision ground truth, on the same scenes, cameras and rays.\n"
      "Without a subcommand it runs the embedded default scene (builtin:default-room).\n"
      "Output: DIR/frames.csv (one row per frame x method x ray type) and DIR/run.json (metadata)."};
  app.require_subcommand(0, 1);
  std::string out_dir, scenes_dir;
  std::vector<std::string> overrides;
  bool quiet = false, no_progress = false;
  auto add_common = [&](CLI::App* a) {
    a->add_option("--out", out_dir, "output folder (default: results/runs/<UTC time>-<config name>)");
    a->add_option("--set", overrides,
                  "override a config key, e.g. --set render.width=640 "
                  "--set 'run.methods=[\"embree-packet16\",\"truth\"]' (repeatable)");
    a->add_option("--scenes", scenes_dir,
                  "folder that \"scenes:...\" paths refer to "
                  "(default: $OQBENCH_SCENES, else ../shared/scenes)");
    a->add_flag("--quiet", quiet, "print nothing but errors");
    a->add_flag("--no-progress", no_progress, "no progress line on stderr");
  };
  add_common(&app);
  CLI::App* run = app.add_subcommand("run", "run the benchmark described by a TOML config");
  std::string config_file, resume_dir;
  run->add_option("config", config_file, "config file (see configs/ and docs/configuration.md)");
  run->add_option("--resume", resume_dir,
                  "continue the stopped run in DIR after its last complete frame (its own config and "
                  "settings; give nothing else)");
  add_common(run);
  CLI::App* list = app.add_subcommand("methods", "list the method names");
  CLI::App* loop = app.add_subcommand(
      "embree-loop",
      "the bare Embree loop: cast the config's primary rays as embree-packet16 does, with nothing of "
      "the harness around it; prints CSV (frame,repeat,cast_ms,mrays_per_s,hits) to stdout");
  std::string loop_config;
  int loop_frames = 0, loop_repeat = 1;
  double loop_idle_ms = 0.0;
  loop->add_option("config", loop_config, "config file (default: the embedded default scene)");
  loop->add_option("--frames", loop_frames, "cast the first N frames of the camera path (default: all)")
      ->check(CLI::Range(0, 1 << 24));
  loop->add_option("--repeat", loop_repeat, "cast each frame K times in a row (default 1)")
      ->check(CLI::Range(1, 1 << 20));
  loop->add_option("--idle-ms", loop_idle_ms,
                   "sleep this long before each cast, as between a harness's casts (default 0)")
      ->check(CLI::Range(0.0, 60000.0));
  loop->add_option("--set", overrides, "override a config key (as for run; repeatable)");
  loop->add_option("--scenes", scenes_dir, "folder that \"scenes:...\" paths refer to (as for run)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every other command-line error is bad input: one line, exit status 2 (README, "Exit codes"),
    // not CLI11's own codes (e.g. 109 for an unknown option, 114 for a repeated one).
    fmt::print(stderr, "oqbench: error: {} (see oqbench --help)\n", e.what());
    return 2;
  }

  try {
    if (*list) {
      for (const auto& n : oqbench::method_names()) fmt::print("{}\n", n);
      return 0;
    }
    if (*loop) {
      const oqbench::BenchConfig c = loop_config.empty() ? oqbench::default_config(overrides, scenes_dir)
                                                         : oqbench::load_config(loop_config, overrides, scenes_dir);
      const oqbench::EmbreeLoopResult r = oqbench::run_embree_loop(c, loop_frames, loop_repeat, loop_idle_ms);
      fmt::print("frame,repeat,cast_ms,mrays_per_s,hits\n");
      const int k = std::max(1, loop_repeat);
      for (std::size_t i = 0; i < r.frame_ms.size(); ++i)
        fmt::print("{},{},{:.4f},{:.4f},{}\n", int(i) / k, int(i) % k, r.frame_ms[i],
                   double(r.rays_per_frame) / (r.frame_ms[i] * 1e3), r.frame_hits[i]);
      return 0;
    }
    if (*run && resume_dir.empty() && config_file.empty())
      throw oqbench::InputError("run: give a CONFIG file, or --resume DIR (see oqbench run --help)");
    if (!resume_dir.empty() && (!config_file.empty() || !overrides.empty() || !scenes_dir.empty() || !out_dir.empty()))
      throw oqbench::InputError(
          "run --resume DIR takes the run's own config, settings and folder: give no CONFIG, "
          "--set, --scenes or --out with it");
    oqbench::RunOptions options;
    oqbench::BenchConfig config;
    if (!resume_dir.empty()) {
      oqbench::ResumePlan plan = oqbench::plan_resume(resume_dir);
      config = std::move(plan.config);
      options = std::move(plan.options);
    } else {
      config = *run ? oqbench::load_config(config_file, overrides, scenes_dir)
                    : oqbench::default_config(overrides, scenes_dir);
      options.out_dir = out_dir;
      options.config_file = *run ? std::filesystem::absolute(config_file).string() : std::string();
      options.overrides = overrides;
      options.scenes_dir = scenes_dir.empty() ? std::string() : std::filesystem::absolute(scenes_dir).string();
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    options.command_line.assign(argv, argv + argc);
    options.progress = !no_progress && !quiet;
    options.quiet = quiet;
    options.stop = &g_stop;
    const oqbench::RunResult r = oqbench::run_benchmark(config, options);
    if (r.frames_resumed > 0 && !quiet)
      fmt::print("resumed {}: {} frames kept, {} cast now\n", r.out_dir.string(), r.frames_resumed,
                 r.frames_done - r.frames_resumed);
    if (r.interrupted) {
      fmt::print(stderr, "interrupted after {} of {} frames; {} keeps them\n", r.frames_done, r.frames_planned,
                 (r.out_dir / "frames.csv").string());
      return 130;
    }
    return 0;
  } catch (const oqbench::InputError& e) {
    fmt::print(stderr, "oqbench: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "oqbench: error: {}\n", e.what());
    return 1;
  }
}
