#include "bench/config_table.hpp"

#include <fmt/format.h>

#include <cmath>

namespace oqbench {

namespace {
std::set<std::string>& asked_keys() {
  static std::set<std::string> keys;
  return keys;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}
}  // namespace

namespace {
void record_positions(const toml::table& t, const std::string& prefix, SourcePositions& out);

void record_node(const toml::node& n, const std::string& path, SourcePositions& out) {
  const toml::source_region& src = n.source();
  if (src.begin.line > 0) out[path] = fmt::format("{}:{}", src.begin.line, src.begin.column);
  if (const toml::table* t = n.as_table()) record_positions(*t, path, out);
  if (const toml::array* a = n.as_array())
    for (std::size_t i = 0; i < a->size(); ++i)
      if (const toml::table* e = a->get(i)->as_table()) record_positions(*e, fmt::format("{}[{}]", path, i), out);
}

void record_positions(const toml::table& t, const std::string& prefix, SourcePositions& out) {
  for (const auto& [k, v] : t)
    record_node(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
}
}  // namespace

SourcePositions source_positions(const toml::table& doc) {
  SourcePositions out;
  record_positions(doc, "", out);
  return out;
}

ConfigTable::ConfigTable(const toml::table& table, std::string path, std::string file, const SourcePositions* positions)
    : table_(&table), path_(std::move(path)), file_(std::move(file)), positions_(positions) {}

std::string ConfigTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ConfigTable::where(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n ? where_node(*n, key_path(key)) : where_node(*table_, path_);
}

std::string ConfigTable::where_node(const toml::node& n, std::string_view path) const {
  const toml::source_region& src = n.source();
  if (src.begin.line > 0) return fmt::format("{}:{}:{}", file_, src.begin.line, src.begin.column);
  return config_location(file_, positions_, path);  // a copy: its document's positions
}

std::vector<std::string> ConfigTable::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

ConfigSite ConfigTable::site() const {
  std::map<std::string, std::string, std::less<>> keys;
  for (const auto& [k, v] : *table_) keys.emplace(std::string(k.str()), where_node(v, key_path(k.str())));
  return ConfigSite(path_, where_node(*table_, path_), std::move(keys));
}

std::string config_location(const std::string& file, const SourcePositions* positions, std::string_view path) {
  if (positions) {
    const auto it = positions->find(path);
    if (it != positions->end()) return fmt::format("{}:{}", file, it->second);
  }
  return file;
}

void ConfigTable::fail(std::string_view key, const std::string& message) const {
  throw InputError(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

std::set<std::string> config_keys_asked() { return asked_keys(); }

const toml::node* ConfigTable::node(std::string_view key) {
  used_.insert(std::string(key));
  asked_keys().insert(key_path(key));
  return table_->get(key);
}

bool ConfigTable::get_bool(std::string_view key, bool def) {
  const toml::node* n = node(key);
  if (!n) return def;
  if (auto v = n->value_exact<bool>()) return *v;
  fail(key, "expected a boolean (true/false), got " + type_name(*n));
}

long long ConfigTable::get_int(std::string_view key, long long def, long long min, long long max) {
  const toml::node* n = node(key);
  if (!n) return def;
  auto v = n->value_exact<int64_t>();
  if (!v) fail(key, "expected an integer, got " + type_name(*n));
  if (*v < min || *v > max) fail(key, fmt::format("{} is out of range [{}, {}]", *v, min, max));
  return *v;
}

double ConfigTable::get_double(std::string_view key, double def) {
  const toml::node* n = node(key);
  if (!n) return def;
  if (auto f = n->value_exact<double>()) {
    if (!std::isfinite(*f)) fail(key, "expected a finite number");
    return *f;
  }
  if (auto i = n->value_exact<int64_t>()) return double(*i);
  fail(key, "expected a number, got " + type_name(*n));
}

std::string ConfigTable::get_string(std::string_view key, const std::string& def) {
  const toml::node* n = node(key);
  if (!n) return def;
  if (auto s = n->value_exact<std::string>()) return *s;
  fail(key, "expected a string, got " + type_name(*n));
}

std::string ConfigTable::get_choice(std::string_view key, const std::string& def,
                                    const std::vector<std::string>& choices) {
  std::string s = get_string(key, def);
  for (const auto& c : choices)
    if (c == s) return s;
  fail(key, fmt::format("'{}' is not one of: {}", s, fmt::join(choices, ", ")));
}

glm::vec3 ConfigTable::get_vec3(std::string_view key, const glm::vec3& def) {
  const toml::node* n = node(key);
  if (!n) return def;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "expected an array of 3 numbers, like [0.0, 1.0, 2.5]");
  glm::vec3 v;
  for (int i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(std::size_t(i));
    if (auto f = e.value_exact<double>())
      v[i] = float(*f);
    else if (auto k = e.value_exact<int64_t>())
      v[i] = float(*k);
    else
      fail(key, "expected an array of 3 numbers, element " + std::to_string(i) + " is " + type_name(e));
    if (!std::isfinite(v[i])) fail(key, "expected finite numbers");
  }
  return v;
}

std::vector<std::string> ConfigTable::get_strings(std::string_view key, const std::vector<std::string>& def) {
  const toml::node* n = node(key);
  if (!n) return def;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of strings, like [\"a\", \"b\"]");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto s = a->get(i)->value_exact<std::string>();
    if (!s) fail(key, "expected an array of strings, element " + std::to_string(i) + " is " + type_name(*a->get(i)));
    out.push_back(*s);
  }
  return out;
}

std::vector<long long> ConfigTable::get_ints(std::string_view key, const std::vector<long long>& def) {
  const toml::node* n = node(key);
  if (!n) return def;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of integers, like [0, -1]");
  std::vector<long long> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = a->get(i)->value_exact<int64_t>();
    if (!v) fail(key, "expected an array of integers, element " + std::to_string(i) + " is " + type_name(*a->get(i)));
    out.push_back(*v);
  }
  return out;
}

std::optional<ConfigTable> ConfigTable::table(std::string_view key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const toml::table* t = n->as_table();
  if (!t) fail(key, "expected a table, got " + type_name(*n));
  return ConfigTable(*t, key_path(key), file_, positions_);
}

std::vector<ConfigTable> ConfigTable::tables(std::string_view key) {
  std::vector<ConfigTable> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of tables, got " + type_name(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = a->get(i)->as_table();
    if (!t) fail(key, fmt::format("element {} is {}, expected a table", i, type_name(*a->get(i))));
    out.emplace_back(*t, fmt::format("{}[{}]", key_path(key), i), file_, positions_);
  }
  return out;
}

void ConfigTable::finish() const {
  for (const auto& [k, v] : *table_) {
    if (!used_.contains(k.str()))
      fail(k.str(), "unknown key (see docs/configuration.md for the keys of [" + path_ + "])");
  }
}

}  // namespace oqbench
