#include "bench/path_name.hpp"

#include <fmt/format.h>

namespace oqbench {

std::string path_name_problem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name == "." || name == "..") return fmt::format("is '{}', which names a folder", name);
  for (const char c : name) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') return fmt::format("holds a path separator '{}'", c);
    if (b < 0x20 || b == 0x7f) return fmt::format("holds a control character (byte 0x{:02x})", b);
  }
  if (name.size() > kMaxNameBytes)
    return fmt::format("is {} bytes long, over the {} a file-name prefix may have", name.size(), kMaxNameBytes);
  return "";
}

std::string printable_name(std::string_view name) {
  std::string out;
  for (const char c : name) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7f)
      out += fmt::format("\\x{:02x}", b);
    else
      out += c;
  }
  return out;
}

}  // namespace oqbench
