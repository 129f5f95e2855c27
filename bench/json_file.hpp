#pragma once
// Writes a toml::table as a JSON document (run.json), atomically (temp file + rename), so a reader
// never sees half a file.
#include <toml++/toml.h>

#include <filesystem>

namespace oqbench {

void write_json_file(const toml::table& doc, const std::filesystem::path& file);

}  // namespace oqbench
