#include "renderer/scene/obj_text_check.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

namespace oqbench {

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find_first_of("\r\n", pos_);
  ++number_;
  if (end == std::string_view::npos) {
    line = text_.substr(pos_);
    pos_ = text_.size();
    return true;
  }
  line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  if (text_[end] == '\r' && pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
  return true;
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t", i);
    if (i == std::string_view::npos) break;
    std::size_t j = line.find_first_of(" \t", i);
    if (j == std::string_view::npos) j = line.size();
    tokens.push_back(line.substr(i, j - i));
    i = j;
  }
  return tokens;
}

bool parse_float_token(std::string_view token, float& value, const char*& why) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars takes '-' only
  double d = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), d);
  if (t.empty() || end != t.data() + t.size() || ec == std::errc::invalid_argument ||
      (t.front() == '-' && token.front() == '+')) {
    why = "not a number";
    return false;
  }
  if (ec == std::errc::result_out_of_range) {
    // Too small for a double is zero for our purposes; too large is an error.
    if (t.find("e-") == std::string_view::npos && t.find("E-") == std::string_view::npos) {
      why = "out of float range";
      return false;
    }
    d = 0.0;
  }
  if (!std::isfinite(d)) {
    why = "not finite";
    return false;
  }
  if (std::fabs(d) > double(std::numeric_limits<float>::max())) {
    why = "out of float range";
    return false;
  }
  value = float(d);
  return true;
}

namespace {

enum Kind { kPosition = 0, kTexcoord = 1, kNormal = 2 };
constexpr const char* kKindName[3] = {"vertex", "texture coordinate", "normal"};
constexpr const char* kKindLine[3] = {"v", "vt", "vn"};

class Checker {
 public:
  explicit Checker(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", file_, line, what));
  }

  void numbers(const std::vector<std::string_view>& tok, std::size_t min_count, std::size_t line) {
    if (tok.size() - 1 < min_count)
      fail(line, fmt::format("'{}' line needs {} numbers, has {}", tok[0], min_count, tok.size() - 1));
    for (std::size_t i = 1; i < tok.size(); ++i) {
      float v;
      const char* why = "";
      if (!parse_float_token(tok[i], v, why))
        fail(line, fmt::format("'{}' line: value '{}' is {}", tok[0], tok[i], why));
    }
  }

  // One index of a face (or l/p) corner, checked against the v/vt/vn lines so far (relative)
  // or, at the end, against all of them (absolute).
  void index(std::string_view text, Kind kind, std::size_t line, std::string_view corner) {
    std::string_view t = text;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    std::int64_t idx = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), idx);
    if (t.empty() || end != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range) ||
        (text.front() == '+' && t.front() == '-'))
      fail(line, fmt::format("face corner '{}': {} index '{}' is not an integer", corner, kKindName[kind], text));
    const std::int64_t limit = std::numeric_limits<std::int32_t>::max();
    if (ec == std::errc::result_out_of_range || idx > limit || idx < -limit)
      fail(line, fmt::format("face corner '{}': {} index {} is out of range", corner, kKindName[kind], text));
    if (idx == 0)
      fail(line,
           fmt::format("face corner '{}': {} index 0 is invalid (OBJ indices start at 1)", corner, kKindName[kind]));
    if (idx < 0) {
      if (std::int64_t(count[kind]) + idx < 0)
        fail(line, fmt::format("face corner '{}': relative {} index {} reaches before the first "
                               "one ({} '{}' lines so far)",
                               corner, kKindName[kind], idx, count[kind], kKindLine[kind]));
    } else if (std::size_t(idx) > max_index[kind]) {
      max_index[kind] = std::size_t(idx);
      max_line[kind] = line;
      max_corner[kind] = std::string(corner);
    }
  }

  // Corners "v", "v/vt", "v//vn", "v/vt/vn".
  void corner(std::string_view c, std::size_t line) {
    std::string_view parts[3];
    std::size_t n = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t slash = c.find('/', start);
      if (n == 3) fail(line, fmt::format("face corner '{}' has more than 3 parts", c));
      parts[n++] = c.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
      if (slash == std::string_view::npos) break;
      start = slash + 1;
    }
    if (parts[0].empty()) fail(line, fmt::format("face corner '{}' has no vertex index", c));
    index(parts[0], kPosition, line, c);
    // "v/" and "v/vt/" are malformed (tinyobjloader would read the next corner's number).
    if (n == 2 && parts[1].empty())
      fail(line, fmt::format("face corner '{}' has an empty texture coordinate index", c));
    if (n >= 2 && !parts[1].empty()) index(parts[1], kTexcoord, line, c);
    if (n == 3) {
      if (parts[2].empty()) fail(line, fmt::format("face corner '{}' has an empty normal index", c));
      index(parts[2], kNormal, line, c);
    }
  }

  // Forward references are checked once the totals are known.
  void finish() const {
    for (int k = 0; k < 3; ++k)
      if (max_index[k] > count[k])
        fail(max_line[k], fmt::format("face corner '{}': {} index {} is out of range (the file has "
                                      "{} '{}' lines)",
                                      max_corner[k], kKindName[k], max_index[k], count[k], kKindLine[k]));
  }

  std::size_t count[3] = {0, 0, 0};

 private:
  const std::string& file_;
  std::size_t max_index[3] = {0, 0, 0};
  std::size_t max_line[3] = {0, 0, 0};
  std::string max_corner[3];
};

}  // namespace

ObjTextFacts check_obj_text(std::string_view text, const std::string& file) {
  ObjTextFacts facts;
  Checker check(file);
  std::set<std::string, std::less<>> seen_materials;
  LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    // Fast path for the common keywords; split only lines that matter.
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    const char c0 = line[first];
    if (c0 != 'v' && c0 != 'f' && c0 != 'l' && c0 != 'p' && c0 != 'u' && c0 != 'm') continue;
    const std::vector<std::string_view> tok = split_tokens(line);
    const std::string_view key = tok[0];
    if (key == "v") {
      check.numbers(tok, 3, n);
      ++check.count[kPosition];
    } else if (key == "vn") {
      check.numbers(tok, 3, n);
      ++check.count[kNormal];
    } else if (key == "vt") {
      check.numbers(tok, 1, n);
      ++check.count[kTexcoord];
    } else if (key == "f" || key == "l" || key == "p") {
      if (key == "f" && tok.size() < 4)
        check.fail(n, fmt::format("face has {} vertices (needs at least 3)", tok.size() - 1));
      for (std::size_t i = 1; i < tok.size(); ++i) check.corner(tok[i], n);
      if (key == "f") {
        ++facts.faces;
        facts.triangles += tok.size() - 3;
      }
    } else if (key == "usemtl") {
      // tinyobjloader takes the first word as the name ("" matches no material: a warning).
      const std::string name = tok.size() > 1 ? std::string(tok[1]) : std::string();
      if (seen_materials.insert(name).second) facts.usemtls.push_back({name, n});
    } else if (key == "mtllib") {
      for (std::size_t i = 1; i < tok.size(); ++i) facts.mtllibs.push_back({std::string(tok[i]), n});
    }
  }
  check.finish();
  facts.positions = check.count[kPosition];
  facts.texcoords = check.count[kTexcoord];
  facts.normals = check.count[kNormal];
  if (facts.faces == 0) throw InputError(fmt::format("{}: no faces ('f' lines)", file));
  return facts;
}

}  // namespace oqbench
