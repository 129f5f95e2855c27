#pragma once
// The columns of frames.csv, in order, as one table: each column's name, how its field is written
// from a FrameRow and, for the columns that `oqbench run --resume` reads back, how the field is
// parsed into one. The header and the rows (bench/csv_writer.cpp) and the resume reader
// (bench/run_resume.cpp) all go through it. Names are stable: scripts rely on them
// (docs/output.md).
#include "bench/frame_row.hpp"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

struct CsvColumn {
  std::string name;
  // The field of a row, before CSV quoting (csv_escape): numbers as "%.6g" (inf, nan), counts as
  // integers, empty where the row has no value.
  std::function<std::string(const FrameRow&)> format;
  // Sets the row's member from the field (unquoted) for the columns resume reads back, else empty.
  // Throws std::logic_error (std::invalid_argument, std::out_of_range) for a field that is not a
  // number.
  std::function<void(FrameRow&, const std::string&)> parse;
};

// Names of FrameStats::pass_ms keys; column "pass_<name>_ms".
const std::vector<std::string>& pass_names();
// Names of FrameStats::counters keys; column "<name>".
const std::vector<std::string>& counter_names();
// Every column of frames.csv, in order.
const std::vector<CsvColumn>& csv_table();
// Their names.
const std::vector<std::string>& csv_columns();
// The column called `name`; std::logic_error when there is none.
const CsvColumn& csv_column(std::string_view name);

}  // namespace oqbench
