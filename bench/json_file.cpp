#include "bench/json_file.hpp"

#include "bench/failpoint.hpp"

#include <fstream>
#include <stdexcept>

namespace oqbench {

void write_json_file(const toml::table& doc, const std::filesystem::path& file) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << toml::json_formatter(doc) << '\n';
    out.flush();
    if (!out) throw std::runtime_error("writing " + tmp.string() + " failed (is the disk full?)");
  }
  failpoint("run-json-tmp");
  std::filesystem::rename(tmp, file);
}

}  // namespace oqbench
