#pragma once
// Appends FrameRows to frames.csv and flushes after every frame, so completed frames survive a
// crash or an interrupted run.
#include "bench/frame_row.hpp"

#include <filesystem>
#include <fstream>

namespace oqbench {

class CsvWriter {
 public:
  explicit CsvWriter(const std::filesystem::path& file);  // writes the header
  // append: continue an existing file (a resumed run), whose header is already there.
  CsvWriter(const std::filesystem::path& file, bool append);
  void write(const FrameRow& row);
  void flush();

 private:
  std::ofstream out_;
  std::filesystem::path file_;
};

// CSV field quoting (RFC 4180) of one value.
std::string csv_escape(const std::string& s);

}  // namespace oqbench
