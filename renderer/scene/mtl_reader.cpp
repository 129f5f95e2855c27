#include "renderer/scene/mtl_reader.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/scene/obj_text_check.hpp"
#include "renderer/scene/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <sstream>

namespace oqbench {
namespace {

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
    auto numbers = [&](std::size_t max_count) {
      if (tok.size() < 2) fail(n, fmt::format("'{}' needs a value", key));
      for (std::size_t i = 1; i < tok.size() && i <= max_count; ++i) {
        float v;
        const char* why = "";
        if (!parse_float_token(tok[i], v, why)) fail(n, fmt::format("'{}' value '{}' is {}", key, tok[i], why));
      }
      return tok.size() - 1;
    };
    auto colour = [&](bool& present, bool& single) {
      const std::size_t count = numbers(3);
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
    } else if (key == "Ke") {
      colour(cur.ke, cur.ke1);
    } else if (key == "Tf" || key == "Kt") {
      colour(cur.tf, cur.tf1);
    } else if (key == "Ns") {
      numbers(1);
      cur.ns = true;
    } else if (key == "Ni") {
      numbers(1);
      cur.ni = true;
    } else if (key == "d") {
      numbers(1);
      cur.d = true;
    } else if (key == "Tr") {
      numbers(1);
      cur.tr = true;
    } else if (key == "illum") {
      int v = 0;
      const std::string_view t = tok.size() > 1 ? tok[1] : std::string_view();
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || ec != std::errc() || end != t.data() + t.size())
        fail(n, fmt::format("'illum' value '{}' is not an integer", t));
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
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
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
    if (std::filesystem::exists(texture, ec))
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
