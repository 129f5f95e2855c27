#include "bench/csv_writer.hpp"

#include "bench/csv_schema.hpp"
#include "renderer/core/contains.hpp"

#include <fmt/format.h>

#include "bench/failpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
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

CsvWriter::CsvWriter(const std::filesystem::path& file, bool append) : file_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (append ? 0 : O_TRUNC), 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot write {}: {}", file.string(), std::strerror(errno)));
  if (append) return;
  const auto& cols = csv_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) pending_ += (i ? "," : "") + cols[i];
  pending_ += '\n';
  write_pending();
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvWriter::flush() {
  if (pending_.empty()) return;
  failpoint("csv-write");
  write_pending();
}

void CsvWriter::write_pending() {
  const off_t before = ::lseek(fd_, 0, SEEK_END);  // where the frame's rows start
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;
      const bool cut = before >= 0 && ::ftruncate(fd_, before) == 0;  // no half frame is left behind
      throw std::runtime_error(fmt::format("writing {} failed: {} ({} of a frame's {} bytes of rows written{})",
                                           file_.string(), std::strerror(e), done, pending_.size(),
                                           cut ? ", then cut off again" : ""));
    }
    done += std::size_t(n);
  }
  pending_.clear();
}

void CsvWriter::write(const FrameRow& r) {
  for (const auto& [k, v] : r.stats.pass_ms) {
    if (!contains(pass_names(), k)) throw std::logic_error("FrameStats pass '" + k + "' has no CSV column");
  }
  for (const auto& [k, v] : r.stats.counters) {
    if (!contains(counter_names(), k)) throw std::logic_error("FrameStats counter '" + k + "' has no CSV column");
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
  pending_ += line;
  pending_ += '\n';
}

}  // namespace oqbench
