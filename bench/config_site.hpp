#pragma once
// Where a config table and its keys were written, kept past the parse for the errors that only
// show once the scene is loaded (a view key that defaults to the scene's own view, a material
// name): they read "<file>:<line>:<column>: <section.key>: <what is wrong>" as ConfigTable's do.
#include <map>
#include <string>
#include <string_view>

namespace oqbench {

class ConfigSite {
 public:
  ConfigSite() = default;
  // The table `path` ("camera", "camera.keyframes[1]") written at `location` ("file:line:column",
  // or "file"), with where each of its keys was written.
  ConfigSite(std::string path, std::string location, std::map<std::string, std::string, std::less<>> key_locations);

  const std::string& path() const { return path_; }
  // "file:line:column" of the table itself.
  const std::string& location() const { return location_; }
  bool has(std::string_view key) const { return keys_.contains(key); }
  std::string key_path(std::string_view key) const;
  // "file:line:column" of the key, or of the table where the key was not given.
  std::string where(std::string_view key) const;
  // InputError "<where(key)>: <key_path(key)>: message".
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

 private:
  std::string path_;
  std::string location_;
  std::map<std::string, std::string, std::less<>> keys_;
};

}  // namespace oqbench
