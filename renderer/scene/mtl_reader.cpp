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

// Checks one MTL file's text and records the keys of each material.
std::vector<MtlMaterialFacts> check_mtl_text(std::string_view text, const std::filesystem::path& file,
                                             std::vector<std::string>& names) {
  const std::string f = file.string();
  auto fail = [&](std::size_t line, const std::string& what) {
    throw InputError(fmt::format("{}:{}: {}", f, line, what));
  };
  std::vector<MtlMaterialFacts> out;
  MtlMaterialFacts none;  // keys before the first newmtl (tinyobjloader drops them)
  LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    const std::vector<std::string_view> tok = split_tokens(line);
    if (tok.empty() || tok[0].front() == '#') continue;
    const std::string_view key = tok[0];
    MtlMaterialFacts& cur = out.empty() ? none : out.back();
    // The numbers of the line (at most max_count are read), each within [lo, hi]: the MTL
    // specification's range for the field (docs/scenes.md, "Material values").
    auto numbers = [&](std::size_t max_count, float lo, float hi, const char* range) {
      if (tok.size() < 2) fail(n, fmt::format("'{}' needs a value", key));
      for (std::size_t i = 1; i < tok.size() && i <= max_count; ++i) {
        float v;
        const char* why = "";
        if (!parse_float_token(tok[i], v, why)) fail(n, fmt::format("'{}' value '{}' is {}", key, tok[i], why));
        if (!(v >= lo && v <= hi)) fail(n, fmt::format("'{}' value '{}' is outside {}", key, tok[i], range));
      }
      return tok.size() - 1;
    };
    // A reflectance or transmittance: a fraction of the light, in [0, 1] per channel.
    auto colour = [&](bool& present, bool& single) {
      const std::size_t count = numbers(3, 0.f, 1.f, "[0, 1] (a fraction of the light)");
      if (count == 2) fail(n, fmt::format("'{}' needs 1 or 3 numbers, has 2", key));
      present = true;
      single = count == 1;
    };
    if (key == "newmtl") {
      if (tok.size() < 2) fail(n, "newmtl without a name");
      // tinyobjloader names the material by the rest of the line.
      std::string_view name = line.substr(std::size_t(tok[1].data() - line.data()));
      name = name.substr(0, name.find_last_not_of(" \t") + 1);
      names.emplace_back(name);
      out.emplace_back();
      out.back().file = file;
      out.back().line = n;
    } else if (key == "Ka") {
      colour(cur.ka, cur.ka1);
    } else if (key == "Kd") {
      colour(cur.kd, cur.kd1);
    } else if (key == "Ks") {
      colour(cur.ks, cur.ks1);
    } else if (key == "Ke") {  // emitted radiance: any non-negative value
      const std::size_t count = numbers(3, 0.f, kFloatMax, "[0, inf) (emitted light is not negative)");
      if (count == 2) fail(n, "'Ke' needs 1 or 3 numbers, has 2");
      cur.ke = true;
      cur.ke1 = count == 1;
    } else if (key == "Tf" || key == "Kt") {
      colour(cur.tf, cur.tf1);
    } else if (key == "Ns") {
      numbers(1, 0.f, kFloatMax, "[0, inf) (a Phong exponent)");
      cur.ns = true;
    } else if (key == "Ni") {
      numbers(1, 0.001f, 10.f, "[0.001, 10] (the MTL specification's range of an index of refraction)");
      cur.ni = true;
    } else if (key == "d") {
      numbers(1, 0.f, 1.f, "[0, 1] (an opacity)");
      cur.d = true;
    } else if (key == "Tr") {
      numbers(1, 0.f, 1.f, "[0, 1] (a transparency)");
      cur.tr = true;
    } else if (key == "illum") {
      int v = 0;
      const std::string_view t = tok.size() > 1 ? tok[1] : std::string_view();
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || ec != std::errc() || end != t.data() + t.size())
        fail(n, fmt::format("'illum' value '{}' is not an integer", t));
      if (v < 0 || v > 10)
        fail(n, fmt::format("'illum' value '{}' is outside [0, 10] (the MTL illumination models)", t));
      cur.illum = true;
    } else if (key == "map_Kd") {
      if (tok.size() < 2) fail(n, "map_Kd without a file name");
      cur.map_kd_line = n;
    }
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
