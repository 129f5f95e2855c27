#pragma once
// Shared by the fuzz targets (tests/fuzz/*_fuzzer.cpp): a private scratch folder the inputs are
// written into, so that each target reads them through the same file paths a user's run takes
// (read_text_file, the .xz decoder, the MTL lookup next to the OBJ), and the splitting of one
// fuzz input into the several files or strings a target needs.
#include <glm/glm.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench::fuzz {

// A folder of this process's own (made on first use under $TMPDIR, or /dev/shm when it exists,
// removed at exit).
const std::filesystem::path& scratch_dir();

// Writes `bytes` to scratch_dir()/name (truncating) and returns the path.
std::filesystem::path write_scratch(const std::string& name, std::string_view bytes);

// The parts of `input` separated by lines that are exactly `marker` (the marker lines dropped):
// "a\n%%\nb" with marker "%%" gives {"a\n", "b"}. At most `max_parts` parts; the last holds the rest.
std::vector<std::string_view> split_parts(std::string_view input, std::string_view marker, std::size_t max_parts);

// Aborts (a finding, with the input saved by libFuzzer) with "<target> fuzzer: invariant broken:
// <what>" unless `ok`.
void require(bool ok, const char* target, const char* what);

inline bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace oqbench::fuzz
