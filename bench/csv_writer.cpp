#include "bench/csv_writer.hpp"

#include "bench/csv_schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace oqbench {

namespace {
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.6g}", v);
}
std::string opt(const std::optional<double>& v) { return v ? num(*v) : std::string(); }
}  // namespace

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

CsvWriter::CsvWriter(const std::filesystem::path& file) : CsvWriter(file, false) {}

CsvWriter::CsvWriter(const std::filesystem::path& file, bool append)
    : out_(file, append ? std::ios::app : std::ios::trunc), file_(file) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  if (append) return;
  const auto& cols = csv_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out_ << (i ? "," : "") << cols[i];
  out_ << '\n';
  out_.flush();
}

void CsvWriter::write(const FrameRow& r) {
  for (const auto& [k, v] : r.stats.pass_ms) {
    bool known = false;
    for (const auto& p : pass_names()) known = known || p == k;
    if (!known) throw std::logic_error("FrameStats pass '" + k + "' has no CSV column");
  }
  for (const auto& [k, v] : r.stats.counters) {
    bool known = false;
    for (const auto& p : counter_names()) known = known || p == k;
    if (!known) throw std::logic_error("FrameStats counter '" + k + "' has no CSV column");
  }
  std::string line = fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", csv_escape(r.scene),
      csv_escape(r.method), r.ray_type, r.bounce, r.frame, r.width, r.height, r.rays, r.hits, num(r.cast_ms),
      num(r.wall_ms), num(r.mrays_s()), r.clock, num(r.build_ms), opt(r.hit_agreement), opt(r.triangle_agreement),
      opt(r.shadow_agreement), opt(r.rmse), opt(r.psnr_db), opt(r.frame_shadow_agreement),
      opt(r.frame_shadow_agreement_exact), r.wrong_hits ? std::to_string(*r.wrong_hits) : std::string(),
      opt(r.t_rel_err_max), opt(r.t_rel_err_mean), opt(r.false_occlusion), opt(r.false_light), opt(r.psnr_ref_db),
      opt(r.ref_false_occlusion), opt(r.ref_false_light));
  for (const auto& p : pass_names()) {
    auto it = r.stats.pass_ms.find(p);
    line += ",";
    if (it != r.stats.pass_ms.end()) line += num(it->second);
  }
  for (const auto& n : counter_names()) {
    auto it = r.stats.counters.find(n);
    line += ",";
    if (it != r.stats.counters.end()) line += std::to_string(it->second);
  }
  for (const char* n : {"box_tests", "tri_tests"}) {
    auto it = r.stats.counters.find(n);
    line += ",";
    if (it != r.stats.counters.end() && r.rays > 0) line += num(double(it->second) / double(r.rays));
  }
  line += ',';
  if (r.stats.gpu_peak_bytes >= 0) line += std::to_string(r.stats.gpu_peak_bytes);
  line += ',';
  line += csv_escape(r.note);
  out_ << line << '\n';
}

void CsvWriter::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing " + file_.string() + " failed");
}

}  // namespace oqbench
