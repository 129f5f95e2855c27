#pragma once
// Reading one TOML table of a config with typed getters that take the key's default, remember the
// keys they read, and reject what they do not know. Every error is an InputError of one line:
//   "<file>:<line>:<column>: <section.key>: <what is wrong>"
#include "bench/config_site.hpp"
#include "renderer/core/errors.hpp"

#include <toml++/toml.h>
#include <glm/glm.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

// Where each key of a parsed config was written ("line:column", by dotted path as ConfigTable
// names keys: "camera.fov", "camera.keyframes[1].position"). toml++ keeps a node's position only
// in the document it parsed, not in copies, so the sections kept for later (camera, shading, oq,
// gl) name their lines through this.
using SourcePositions = std::map<std::string, std::string, std::less<>>;
// Every key of `doc` and of its nested tables and arrays of tables.
SourcePositions source_positions(const toml::table& doc);
// "file:line:column" of a key path, or just "file" where it has no position (set with --set, or
// not in `positions`).
std::string config_location(const std::string& file, const SourcePositions* positions, std::string_view path);

// Every key path ("render.width", "shading.materials") a ConfigTable getter or table() has asked for
// in this process, for `oqbench config-keys` (config_keys() in bench/config.hpp).
std::set<std::string> config_keys_asked();

class ConfigTable {
 public:
  // `table` belongs to a document parsed from `file`; `path` is its dotted name ("camera").
  ConfigTable(const toml::table& table, std::string path, std::string file, const SourcePositions* positions = nullptr);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool has(std::string_view key) const { return table_->contains(key); }
  // The table's keys, in order.
  std::vector<std::string> keys() const;
  // Where the table and each of its keys were written (as where() says), for errors found after
  // the parse.
  ConfigSite site() const;

  bool get_bool(std::string_view key, bool def);
  long long get_int(std::string_view key, long long def, long long min, long long max);
  double get_double(std::string_view key, double def);
  std::string get_string(std::string_view key, const std::string& def);
  // A string that must be one of `choices`.
  std::string get_choice(std::string_view key, const std::string& def, const std::vector<std::string>& choices);
  glm::vec3 get_vec3(std::string_view key, const glm::vec3& def);
  std::vector<std::string> get_strings(std::string_view key, const std::vector<std::string>& def);
  std::vector<long long> get_ints(std::string_view key, const std::vector<long long>& def);

  // A sub-table (nullopt if absent); an array of tables (empty if absent).
  std::optional<ConfigTable> table(std::string_view key);
  std::vector<ConfigTable> tables(std::string_view key);

  // Throws for the first key of the table that no getter asked for.
  void finish() const;

  // "<file>:<line>:<col>: <path.key>: message" for the key (or the table if absent).
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  std::string where(std::string_view key) const;
  std::string key_path(std::string_view key) const;

 private:
  const toml::node* node(std::string_view key);
  std::string where_node(const toml::node& n, std::string_view path) const;
  const toml::table* table_;
  std::string path_;
  std::string file_;
  const SourcePositions* positions_ = nullptr;  // for tables copied out of their document
  std::set<std::string, std::less<>> used_;
};

}  // namespace oqbench
