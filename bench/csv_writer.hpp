#pragma once
// Appends FrameRows to frames.csv and writes them out after every frame, all of a frame's rows in
// one write(2) to a file opened for appending, so completed frames survive a crash, a kill or an
// interrupted run, and a kill never leaves half a row (docs/reliability.md).
#include "bench/frame_row.hpp"

#include <filesystem>
#include <string>

namespace oqbench {

class CsvWriter {
 public:
  explicit CsvWriter(const std::filesystem::path& file);  // writes the header
  // append: continue an existing file (a resumed run), whose header is already there.
  CsvWriter(const std::filesystem::path& file, bool append);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void write(const FrameRow& row);  // into the frame's buffer
  // The buffered rows to the file in one write; throws std::runtime_error naming the file and the
  // system's reason (e.g. a full disk) when they do not all reach it.
  void flush();

 private:
  void write_pending();
  int fd_ = -1;
  std::filesystem::path file_;
  std::string pending_;
};

// CSV field quoting (RFC 4180) of one value.
std::string csv_escape(const std::string& s);

}  // namespace oqbench
