#pragma once
// Resuming a run that stopped before its last frame (oqbench run --resume DIR): killed, interrupted
// (Ctrl-C, SIGTERM), pre-empted or failed. The config comes from DIR/run.json's "invocation" (the
// config file, --set overrides and --scenes it was started with), read again and required to
// resolve to the same "config" and "scene" as run.json records; the binary must be the revision
// that started it. Frames [0, frames_done) stay in frames.csv (a partial last line or rows of a
// later frame are dropped); they are replayed untimed through the methods that keep state across
// frames (the OQ method's query-pair hierarchies: replaying the same casts rebuilds them exactly,
// with the same re-query random sequence), and the run goes on from frame frames_done.
#include "bench/config.hpp"
#include "bench/run/run_benchmark.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace oqbench {

struct ResumePlan {
  BenchConfig config;
  RunOptions options;  // out_dir = DIR, resume_frames, resume_previous, the invocation
};

// Reads DIR/run.json. InputError (one line, exit status 2) when there is nothing to resume (no
// run.json, a complete run), when the run is still going (status "running" with a live oqbench
// process of the recorded pid on this host), when this binary is another revision, or when the
// run.json predates resuming (no "invocation").
ResumePlan plan_resume(const std::filesystem::path& dir);

// InputError naming `file` and the block when the resumed run's "config" or "scene" (from
// `new_doc`, the new run.json) differ from the previous run.json's text `previous`.
void check_resume_matches(const toml::table& new_doc, const std::string& previous, const std::filesystem::path& file);

// What the totals of run.json's summary need from a row already written.
struct KeptRow {
  std::string method, ray_type;
  int bounce = 0;
  std::uint64_t rays = 0;
  double cast_ms = 0.0;
  std::optional<double> agreement;  // shadow_agreement of shadow rows, else hit_agreement
};
// Rewrites `csv` with its header and the rows of frames [0, frames) only; returns those rows.
std::vector<KeptRow> keep_frames(const std::filesystem::path& csv, int frames);

}  // namespace oqbench
