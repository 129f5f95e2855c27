#include "bench/csv_writer.hpp"

#include "bench/csv_schema.hpp"
#include "renderer/core/contains.hpp"

#include <fmt/format.h>

#include "bench/failpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace oqbench {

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
  const std::vector<CsvColumn>& table = csv_table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i) pending_ += ',';
    pending_ += csv_escape(table[i].format(r));
  }
  pending_ += '\n';
}

}  // namespace oqbench
