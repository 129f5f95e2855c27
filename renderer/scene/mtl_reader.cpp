#include "renderer/scene/mtl_reader.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/scene/obj_text_check.hpp"
#include "renderer/scene/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <sstream>

namespace oqbench {
namespace {

constexpr float kFloatMax = std::numeric_limits<float>::max();

// One line of an MTL file: its tokens, and the checks of its values against the MTL
// specification's range for the field (docs/scenes.md, "Material values").
struct MtlLine {
  const std::string& file;
  std::size_t number;
  std::vector<std::string_view> tok;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", file, number, what));
  }
  // The line's numbers (at most max_count are read), each within [lo, hi]; returns how many it has.
  std::size_t numbers(std::size_t max_count, float lo, float hi, const char* range) const {
    if (tok.size() < 2) fail(fmt::format("'{}' needs a value", tok[0]));
    for (std::size_t i = 1; i < tok.size() && i <= max_count; ++i) {
      float v;
      const char* why = "";
      if (!parse_float_token(tok[i], v, why)) fail(fmt::format("'{}' value '{}' is {}", tok[0], tok[i], why));
      if (!(v >= lo && v <= hi)) fail(fmt::format("'{}' value '{}' is outside {}", tok[0], tok[i], range));
    }
    return tok.size() - 1;
  }
  // A colour: 1 or 3 numbers within [lo, hi]; returns whether it is one (a grey).
  bool colour(float lo, float hi, const char* range) const {
    const std::size_t count = numbers(3, lo, hi, range);
    if (count == 2) fail(fmt::format("'{}' needs 1 or 3 numbers, has 2", tok[0]));
    return count == 1;
  }
  void integer(int lo, int hi, const char* range) const {
    int v = 0;
    const std::string_view t = tok.size() > 1 ? tok[1] : std::string_view();
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size())
      fail(fmt::format("'{}' value '{}' is not an integer", tok[0], t));
    if (v < lo || v > hi) fail(fmt::format("'{}' value '{}' is outside {}", tok[0], t, range));
  }
};

// Checks the values of one material key and records it in `cur`; other keys are left to
// tinyobjloader, which ignores what it does not know.
void check_material_key(const MtlLine& l, MtlMaterialFacts& cur) {
  constexpr const char* kFraction = "[0, 1] (a fraction of the light)";  // a reflectance or transmittance
  const std::string_view key = l.tok[0];
  if (key == "Ka") {
    cur.ka1 = l.colour(0.f, 1.f, kFraction);
    cur.ka = true;
  } else if (key == "Kd") {
    cur.kd1 = l.colour(0.f, 1.f, kFraction);
    cur.kd = true;
  } else if (key == "Ks") {
    cur.ks1 = l.colour(0.f, 1.f, kFraction);
    cur.ks = true;
  } else if (key == "Tf" || key == "Kt") {
    cur.tf1 = l.colour(0.f, 1.f, kFraction);
    cur.tf = true;
  } else if (key == "Ke") {  // emitted radiance: any non-negative value
    cur.ke1 = l.colour(0.f, kFloatMax, "[0, inf) (emitted light is not negative)");
    cur.ke = true;
  } else if (key == "Ns") {
    l.numbers(1, 0.f, kFloatMax, "[0, inf) (a Phong exponent)");
    cur.ns = true;
  } else if (key == "Ni") {
    l.numbers(1, 0.001f, 10.f, "[0.001, 10] (the MTL specification's range of an index of refraction)");
    cur.ni = true;
  } else if (key == "d") {
    l.numbers(1, 0.f, 1.f, "[0, 1] (an opacity)");
    cur.d = true;
  } else if (key == "Tr") {
    l.numbers(1, 0.f, 1.f, "[0, 1] (a transparency)");
    cur.tr = true;
  } else if (key == "illum") {
    l.integer(0, 10, "[0, 10] (the MTL illumination models)");
    cur.illum = true;
  } else if (key == "map_Kd") {
    if (l.tok.size() < 2) l.fail("map_Kd without a file name");
    cur.map_kd_line = l.number;
  }
}

// Checks one MTL file's text and records the keys of each material.
std::vector<MtlMaterialFacts> check_mtl_text(std::string_view text, const std::filesystem::path& file,
                                             std::vector<std::string>& names) {
  const std::string f = file.string();
  std::vector<MtlMaterialFacts> out;
  MtlMaterialFacts none;  // keys before the first newmtl (tinyobjloader drops them)
  LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const MtlLine l{f, lines.number(), split_tokens(line)};
    if (l.tok.empty() || l.tok[0].front() == '#') continue;
    if (l.tok[0] != "newmtl") {
      check_material_key(l, out.empty() ? none : out.back());
      continue;
    }
    if (l.tok.size() < 2) l.fail("newmtl without a name");
    // tinyobjloader names the material by the rest of the line.
    std::string_view name = line.substr(std::size_t(l.tok[1].data() - line.data()));
    name = name.substr(0, name.find_last_not_of(" \t") + 1);
    names.emplace_back(name);
    out.emplace_back();
    out.back().file = file;
    out.back().line = l.number;
  }
  return out;
}

glm::vec3 colour_of(const tinyobj::real_t* c, bool single) {
  return single ? glm::vec3(float(c[0])) : glm::vec3(float(c[0]), float(c[1]), float(c[2]));
}

}  // namespace

std::filesystem::path MtlReader::resolve(const std::string& mtl_name) const {
  std::string name = mtl_name;
  std::replace(name.begin(), name.end(), '\\', '/');  // files written on Windows
  return folder_ / name;
}

bool MtlReader::operator()(const std::string& mtl_name, std::vector<tinyobj::material_t>* materials,
                           std::map<std::string, int>* material_map, std::string* warn, std::string* err) {
  const std::filesystem::path file = resolve(mtl_name);
  // Not there is a warning (the default material stands in); any other file-system error (a symlink
  // loop, no permission) is bad input, raised by read_text_file below.
  std::error_code ec;
  if (!std::filesystem::exists(file, ec) && (!ec || ec == std::errc::no_such_file_or_directory)) {
    missing_.push_back(mtl_name);
    return false;
  }
  std::string text;
  try {
    text = read_text_file(file);
  } catch (const InputError& e) {
    std::size_t line = 0;
    for (const ObjTextFacts::NamedLine& lib : mtllibs_)
      if (lib.name == mtl_name) {
        line = lib.line;
        break;
      }
    throw InputError(
        fmt::format("{}:{}: material library '{}' cannot be read: {}", obj_file_, line, mtl_name, e.what()));
  }
  std::vector<std::string> names;
  std::vector<MtlMaterialFacts> facts = check_mtl_text(text, file, names);
  for (std::size_t i = 0; i < names.size(); ++i) facts_.emplace(names[i], std::move(facts[i]));
  std::istringstream in(text);
  tinyobj::LoadMtl(material_map, materials, &in, warn, err);
  return true;
}

const MtlMaterialFacts* MtlReader::facts(const std::string& material_name) const {
  const auto it = facts_.find(material_name);
  return it == facts_.end() ? nullptr : &it->second;
}

Material to_material(const tinyobj::material_t& m, const MtlMaterialFacts* facts, std::vector<std::string>& warnings) {
  Material out;
  out.name = m.name.empty() ? "unnamed" : m.name;
  if (!facts) return out;
  const MtlMaterialFacts& f = *facts;
  if (f.ka) out.ka = colour_of(m.ambient, f.ka1);
  if (f.kd) out.kd = colour_of(m.diffuse, f.kd1);
  if (f.ks) out.ks = colour_of(m.specular, f.ks1);
  if (f.ke) out.ke = colour_of(m.emission, f.ke1);
  if (f.tf) out.tf = colour_of(m.transmittance, f.tf1);
  if (f.ns) out.ns = float(m.shininess);
  if (f.ni) out.ni = float(m.ior);
  if (f.d || f.tr) out.d = float(m.dissolve);  // tinyobjloader: d wins, else 1 - Tr
  if (f.illum) out.illum = m.illum;
  if (f.map_kd_line && !m.diffuse_texname.empty()) {
    std::string name = m.diffuse_texname;
    std::replace(name.begin(), name.end(), '\\', '/');
    std::error_code ec;
    const std::filesystem::path texture = std::filesystem::absolute(f.file.parent_path() / name, ec).lexically_normal();
    const bool there = std::filesystem::exists(texture, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw InputError(fmt::format("{}:{}: map_Kd '{}' cannot be read: {}: {}", f.file.string(), f.map_kd_line,
                                   m.diffuse_texname, texture.string(), ec.message()));
    if (there)
      out.diffuse_texture = texture.string();
    else
      warnings.push_back(
          fmt::format("{}:{}: map_Kd '{}' not found ({}); material '{}' is drawn "
                      "without it",
                      f.file.string(), f.map_kd_line, m.diffuse_texname, texture.string(), out.name));
  }
  return out;
}

}  // namespace oqbench
