#include "bench/config_site.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>

namespace oqbench {

ConfigSite::ConfigSite(std::string path, std::string location,
                       std::map<std::string, std::string, std::less<>> key_locations)
    : path_(std::move(path)), location_(std::move(location)), keys_(std::move(key_locations)) {}

std::string ConfigSite::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ConfigSite::where(std::string_view key) const {
  const auto it = keys_.find(key);
  return it != keys_.end() ? it->second : location_;
}

void ConfigSite::fail(std::string_view key, const std::string& message) const {
  throw InputError(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

}  // namespace oqbench
