#include "fuzz/fuzz_support.hpp"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace oqbench::fuzz {
namespace fs = std::filesystem;

namespace {
fs::path make_scratch() {
  const char* env = std::getenv("TMPDIR");
  fs::path base =
      env && *env ? fs::path(env) : (fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path());
  std::string tmpl = (base / "oqbench-fuzz-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("fuzz: cannot make a scratch folder under " + base.string());
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(scratch_dir(), ec);
  });
  return tmpl;
}
}  // namespace

const fs::path& scratch_dir() {
  static const fs::path dir = make_scratch();
  return dir;
}

fs::path write_scratch(const std::string& name, std::string_view bytes) {
  const fs::path p = scratch_dir() / name;
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) throw std::runtime_error("fuzz: cannot write " + p.string());
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("fuzz: cannot write " + p.string());
  return p;
}

void require(bool ok, const char* target, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "%s fuzzer: invariant broken: %s\n", target, what);
  std::abort();
}

std::vector<std::string_view> split_parts(std::string_view input, std::string_view marker, std::size_t max_parts) {
  std::vector<std::string_view> parts;
  std::size_t start = 0, line = 0;
  while (line <= input.size() && parts.size() + 1 < max_parts) {
    std::size_t end = input.find('\n', line);
    const std::size_t line_end = end == std::string_view::npos ? input.size() : end;
    if (input.substr(line, line_end - line) == marker) {
      parts.push_back(input.substr(start, line - start));
      start = end == std::string_view::npos ? input.size() : end + 1;
    }
    if (end == std::string_view::npos) break;
    line = end + 1;
  }
  parts.push_back(input.substr(start));
  return parts;
}

}  // namespace oqbench::fuzz
