// oqbench: the command line. See README.md ("Usage", exit codes) and `oqbench --help`.
#include "bench/config.hpp"
#include "bench/embree_loop.hpp"
#include "bench/method_registry.hpp"
#include "bench/run/run_benchmark.hpp"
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
#include <optional>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// What the command line gave.
struct CommandLine {
  // Every subcommand's (and the bare command's, which runs the embedded default).
  std::string out_dir, scenes_dir;
  std::vector<std::string> overrides;
  bool quiet = false, no_progress = false;
  // run
  std::string config_file, resume_dir;
  // embree-loop
  std::string loop_config;
  int loop_frames = 0, loop_repeat = 1;
  double loop_idle_ms = 0.0;
};

struct Subcommands {
  CLI::App* run = nullptr;
  CLI::App* methods = nullptr;
  CLI::App* config_keys = nullptr;
  CLI::App* embree_loop = nullptr;
};

void add_common_options(CLI::App* a, CommandLine& c) {
  a->add_option("--out", c.out_dir, "output folder (default: results/runs/<UTC time>-<config name>)");
  a->add_option("--set", c.overrides,
                "override a config key, e.g. --set render.width=640 "
                "--set 'run.methods=[\"embree-packet16\",\"truth\"]' (repeatable)");
  a->add_option("--scenes", c.scenes_dir,
                "folder that \"scenes:...\" paths refer to "
                "(default: $OQBENCH_SCENES, else ../shared/scenes)");
  a->add_flag("--quiet", c.quiet, "print nothing but errors");
  a->add_flag("--no-progress", c.no_progress, "no progress line on stderr");
}

Subcommands add_subcommands(CLI::App& app, CommandLine& c) {
  Subcommands s;
  s.run = app.add_subcommand("run", "run the benchmark described by a TOML config");
  s.run->add_option("config", c.config_file, "config file (see configs/ and docs/configuration.md)");
  s.run->add_option("--resume", c.resume_dir,
                    "continue the stopped run in DIR after its last complete frame (its own config and "
                    "settings; give nothing else)");
  add_common_options(s.run, c);
  s.methods = app.add_subcommand("methods", "list the method names");
  s.config_keys = app.add_subcommand("config-keys", "list every config key (section.key), one a line");
  s.embree_loop = app.add_subcommand(
      "embree-loop",
      "the bare Embree loop: cast the config's primary rays as embree-packet16 does, with nothing of "
      "the harness around it; prints CSV (frame,repeat,cast_ms,mrays_per_s,hits) to stdout");
  CLI::App* loop = s.embree_loop;
  loop->add_option("config", c.loop_config, "config file (default: the embedded default scene)");
  loop->add_option("--frames", c.loop_frames, "cast the first N frames of the camera path (default: all)")
      ->check(CLI::Range(0, 1 << 24));
  loop->add_option("--repeat", c.loop_repeat, "cast each frame K times in a row (default 1)")
      ->check(CLI::Range(1, 1 << 20));
  loop->add_option("--idle-ms", c.loop_idle_ms,
                   "sleep this long before each cast, as between a harness's casts (default 0)")
      ->check(CLI::Range(0.0, 60000.0));
  loop->add_option("--set", c.overrides, "override a config key (as for run; repeatable)");
  loop->add_option("--scenes", c.scenes_dir, "folder that \"scenes:...\" paths refer to (as for run)");
  return s;
}

// nullopt to go on, else the exit status: 0 after --help, 2 for a bad command line.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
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
  return std::nullopt;
}

int list_methods() {
  for (const auto& n : oqbench::method_names()) fmt::print("{}\n", n);
  return 0;
}

int embree_loop(const CommandLine& c) {
  const oqbench::BenchConfig config = c.loop_config.empty()
                                          ? oqbench::default_config(c.overrides, c.scenes_dir)
                                          : oqbench::load_config(c.loop_config, c.overrides, c.scenes_dir);
  const oqbench::EmbreeLoopResult r = oqbench::run_embree_loop(config, c.loop_frames, c.loop_repeat, c.loop_idle_ms);
  fmt::print("frame,repeat,cast_ms,mrays_per_s,hits\n");
  const int k = std::max(1, c.loop_repeat);
  for (std::size_t i = 0; i < r.frame_ms.size(); ++i)
    fmt::print("{},{},{:.4f},{:.4f},{}\n", int(i) / k, int(i) % k, r.frame_ms[i],
               double(r.rays_per_frame) / (r.frame_ms[i] * 1e3), r.frame_hits[i]);
  return 0;
}

// `oqbench run CONFIG`, `oqbench run --resume DIR`, or (from_file false) the embedded default.
int run(const CommandLine& c, bool from_file, int argc, char** argv) {
  if (from_file && c.resume_dir.empty() && c.config_file.empty())
    throw oqbench::InputError("run: give a CONFIG file, or --resume DIR (see oqbench run --help)");
  if (!c.resume_dir.empty() &&
      (!c.config_file.empty() || !c.overrides.empty() || !c.scenes_dir.empty() || !c.out_dir.empty()))
    throw oqbench::InputError(
        "run --resume DIR takes the run's own config, settings and folder: give no CONFIG, "
        "--set, --scenes or --out with it");
  oqbench::RunOptions options;
  oqbench::BenchConfig config;
  if (!c.resume_dir.empty()) {
    oqbench::ResumePlan plan = oqbench::plan_resume(c.resume_dir);
    config = std::move(plan.config);
    options = std::move(plan.options);
  } else {
    config = from_file ? oqbench::load_config(c.config_file, c.overrides, c.scenes_dir)
                       : oqbench::default_config(c.overrides, c.scenes_dir);
    options.out_dir = c.out_dir;
    options.config_file = from_file ? std::filesystem::absolute(c.config_file).string() : std::string();
    options.overrides = c.overrides;
    options.scenes_dir = c.scenes_dir.empty() ? std::string() : std::filesystem::absolute(c.scenes_dir).string();
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  options.command_line.assign(argv, argv + argc);
  options.progress = !c.no_progress && !c.quiet;
  options.quiet = c.quiet;
  options.stop = &g_stop;
  const oqbench::RunResult r = oqbench::run_benchmark(config, options);
  if (r.frames_resumed > 0 && !c.quiet)
    fmt::print("resumed {}: {} frames kept, {} cast now\n", r.out_dir.string(), r.frames_resumed,
               r.frames_done - r.frames_resumed);
  if (r.interrupted) {
    fmt::print(stderr, "interrupted after {} of {} frames; {} keeps them\n", r.frames_done, r.frames_planned,
               (r.out_dir / "frames.csv").string());
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "oqbench - ray casting with occlusion queries in the OpenGL pipeline (the OQ method) against\n"
      "Embree packet tracers and a double-precision ground truth, on the same scenes, cameras and rays.\n"
      "Without a subcommand it runs the embedded default scene (builtin:default-room).\n"
      "Output: DIR/frames.csv (one row per frame x method x ray type) and DIR/run.json (metadata)."};
  app.require_subcommand(0, 1);
  CommandLine c;
  add_common_options(&app, c);
  const Subcommands sub = add_subcommands(app, c);
  if (const std::optional<int> status = parse_command_line(app, argc, argv)) return *status;
  try {
    if (*sub.methods) return list_methods();
    if (*sub.config_keys) {
      for (const std::string& k : oqbench::config_keys()) fmt::print("{}\n", k);
      return 0;
    }
    if (*sub.embree_loop) return embree_loop(c);
    return run(c, bool(*sub.run), argc, argv);
  } catch (const oqbench::InputError& e) {
    fmt::print(stderr, "oqbench: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "oqbench: error: {}\n", e.what());
    return 1;
  }
}
