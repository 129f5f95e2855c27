#pragma once
// Writes a toml::table as a JSON document (run.json), atomically (temp file + rename), so a reader
// never sees half a file.
#include <toml++/toml.h>

#include <filesystem>

namespace oqbench {

void write_json_file(const toml::table& doc, const std::filesystem::path& file);

// A float as the double its shortest decimal form reads as, for a JSON number (0.001f is written
// 0.001, not 0.0010000000474974513).
double as_written(float f);

}  // namespace oqbench
