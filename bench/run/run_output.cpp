#include "bench/run/run_output.hpp"

#include "bench/json_file.hpp"
#include "bench/ray_plan_table.hpp"
#include "bench/run_resume.hpp"
#include "bench/system_info.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

namespace oqbench {

namespace fs = std::filesystem;

RunOutput::RunOutput(fs::path dir, const BenchConfig& config, const RunOptions& options, const RunSetup& setup,
                     const MemoryCheck& memory)
    : dir_(std::move(dir)),
      meta_(config, setup.scene, setup.stats, setup.light, options.command_line),
      kept_(options.resume_frames) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(fmt::format("{}: cannot make the run folder: {}", dir_.string(), ec.message()));
  meta_.set_ray_plan(ray_plan_table(setup.plan, setup.tracer.sampled));
  meta_.set_memory_estimate(memory.estimate, memory.available);
  meta_.set_invocation(options.config_file, options.overrides, options.scenes_dir);
  if (kept_ > 0) {
    check_resume_matches(meta_.document(), options.resume_previous, dir_ / "run.json");
    for (const KeptRow& r : keep_frames(dir_ / "frames.csv", kept_)) totals_.add(r);
    meta_.add_resume(kept_);
  }
  meta_.set_status("running", kept_, setup.frames());
  write_json();
  csv_.emplace(dir_ / "frames.csv", kept_ > 0);
}

void RunOutput::write_rows(const std::vector<FrameRow>& rows) {
  for (const auto& r : rows) totals_.add(r);
  for (const auto& r : rows) csv_->write(r);
  csv_->flush();
}

void RunOutput::frame_done(int frames_done, int frames_planned, const RunMethods& methods) {
  meta_.set_status("running", frames_done, frames_planned);
  record_memory(methods);
  write_json();
}

void RunOutput::finish(bool interrupted, int frames_done, int frames_planned, const RunMethods& methods) {
  meta_.set_status(interrupted ? "interrupted" : "complete", frames_done, frames_planned);
  record_memory(methods);
  for (const auto& [key, t] : totals_.by_key())
    meta_.add_summary(key.method, key.ray_type, key.bounce, t.rays, t.cast_ms, t.frames,
                      t.validated ? std::optional<double>(t.min_agreement) : std::nullopt);
  write_json();
}

void RunOutput::fail(const std::string& error, int frames_done, int frames_planned) {
  meta_.set_failed(error, frames_done, frames_planned);
  write_json();
}

void RunOutput::write_json() const { write_json_file(meta_.document(), dir_ / "run.json"); }

void RunOutput::record_memory(const RunMethods& methods) {
  for (const auto& m : methods.methods()) meta_.set_method_memory(m.name, m.caster->memory_info());
  meta_.set_peak_rss(peak_rss_bytes());
}

}  // namespace oqbench
