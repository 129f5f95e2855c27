#include "bench/json_file.hpp"

#include "bench/failpoint.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

namespace oqbench {

double as_written(float f) { return std::stod(fmt::format("{}", f)); }

void write_json_file(const toml::table& doc, const std::filesystem::path& file) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  std::ostringstream text;
  text << toml::json_formatter(doc) << '\n';
  const std::string s = text.str();
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp.string(), std::strerror(errno)));
  errno = 0;
  const bool written = std::fwrite(s.data(), 1, s.size(), f) == s.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed)
    throw std::runtime_error(fmt::format("writing {} failed: {}", tmp.string(),
                                         std::strerror(write_errno ? write_errno
                                                       : errno     ? errno
                                                                   : EIO)));
  failpoint("run-json-tmp");
  std::filesystem::rename(tmp, file);
}

}  // namespace oqbench
