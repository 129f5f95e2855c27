#include "renderer/scene/obj_loader.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/mtl_reader.hpp"
#include "renderer/scene/obj_text_check.hpp"
#include "renderer/scene/text_file.hpp"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace oqbench {
namespace {

bool ends_with_nocase(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), s.end() - std::ptrdiff_t(suffix.size()),
                    [](char a, char b) { return std::tolower((unsigned char)a) == std::tolower((unsigned char)b); });
}

std::string scene_name(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  if (ends_with_nocase(name, ".xz")) name.resize(name.size() - 3);
  if (ends_with_nocase(name, ".obj")) name.resize(name.size() - 4);
  return name.empty() ? path.filename().string() : name;
}

glm::vec3 at3(const std::vector<tinyobj::real_t>& v, int i) {
  return {float(v[3 * std::size_t(i)]), float(v[3 * std::size_t(i) + 1]), float(v[3 * std::size_t(i) + 2])};
}

// Warnings for mtllib files that were not found and usemtl names no MTL defines.
void add_material_warnings(Scene& s, const std::string& file, const ObjTextFacts& facts, const MtlReader& mtl,
                           const std::vector<tinyobj::material_t>& materials) {
  std::set<std::string> reported;
  for (const std::string& name : mtl.missing())
    for (const ObjTextFacts::NamedLine& lib : facts.mtllibs)
      if (lib.name == name && reported.insert(name).second)
        s.warnings.push_back(
            fmt::format("{}:{}: material library '{}' not found ({}); its "
                        "materials are replaced by the default material",
                        file, lib.line, name, mtl.resolve(name).string()));
  std::set<std::string> defined;
  for (const tinyobj::material_t& m : materials) defined.insert(m.name);
  for (const ObjTextFacts::NamedLine& use : facts.usemtls)
    if (!defined.count(use.name))
      s.warnings.push_back(
          fmt::format("{}:{}: usemtl '{}' names no material of the material "
                      "libraries; the default material is used",
                      file, use.line, use.name));
}

// Fills s.materials with the materials faces use, in MTL order, then the default one if any face
// has none; returns the Scene material id of every tinyobjloader material id, and of -1 (the
// default) at the end.
std::vector<std::uint32_t> add_used_materials(Scene& s, const std::vector<tinyobj::shape_t>& shapes,
                                              const std::vector<tinyobj::material_t>& materials, const MtlReader& mtl) {
  std::vector<bool> used(materials.size(), false);
  bool uses_default = false;
  for (const tinyobj::shape_t& shape : shapes)
    for (int id : shape.mesh.material_ids) {
      if (id >= 0 && std::size_t(id) < materials.size())
        used[std::size_t(id)] = true;
      else
        uses_default = true;
    }
  std::vector<std::uint32_t> scene_id(materials.size() + 1, 0);
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (used[i]) {
      scene_id[i] = std::uint32_t(s.materials.size());
      s.materials.push_back(to_material(materials[i], mtl.facts(materials[i].name), s.warnings));
    }
  scene_id.back() = std::uint32_t(s.materials.size());
  if (uses_default || s.materials.empty()) s.materials.push_back(Material{});
  return scene_id;
}

// Appends every face, fan-triangulated, with per-corner normals (the file's, else the face
// normal) and texcoords (when the file has any).
void add_triangles(Scene& s, const std::string& file, const tinyobj::attrib_t& attrib,
                   const std::vector<tinyobj::shape_t>& shapes, const std::vector<std::uint32_t>& scene_material,
                   std::size_t expected) {
  const bool keep_texcoords = !attrib.texcoords.empty();
  s.positions.reserve(3 * expected);
  s.normals.reserve(3 * expected);
  s.material_ids.reserve(expected);
  if (keep_texcoords) s.texcoords.reserve(3 * expected);
  const std::size_t n_positions = attrib.vertices.size() / 3, n_normals = attrib.normals.size() / 3,
                    n_texcoords = attrib.texcoords.size() / 2;
  const std::uint32_t default_material = scene_material.back();
  std::size_t corners_with_normals = 0, bad_normals = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    const tinyobj::mesh_t& mesh = shape.mesh;
    std::size_t base = 0;
    for (std::size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
      const std::size_t nv = mesh.num_face_vertices[f];
      const int mid = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      const std::uint32_t material = (mid >= 0 && std::size_t(mid) + 1 < scene_material.size())
                                         ? scene_material[std::size_t(mid)]
                                         : default_material;
      for (std::size_t k = 1; k + 1 < nv; ++k) {
        const tinyobj::index_t idx[3] = {mesh.indices[base], mesh.indices[base + k], mesh.indices[base + k + 1]};
        // check_obj_text has validated every index; this guards against tinyobjloader reading
        // a line differently, so that a disagreement is an error and never a wild read.
        for (const tinyobj::index_t& i : idx)
          if (i.vertex_index < 0 || std::size_t(i.vertex_index) >= n_positions ||
              std::size_t(i.normal_index + 1) > n_normals || std::size_t(i.texcoord_index + 1) > n_texcoords)
            throw InputError(fmt::format("{}: triangle {} has a corner index out of range", file, s.triangle_count()));
        glm::vec3 p[3];
        for (int c = 0; c < 3; ++c) p[c] = at3(attrib.vertices, idx[c].vertex_index);
        const glm::vec3 fn = face_normal(p[0], p[1], p[2]);
        for (int c = 0; c < 3; ++c) {
          s.positions.push_back(p[c]);
          glm::vec3 n = fn;
          if (idx[c].normal_index >= 0) {
            const glm::vec3 vn = at3(attrib.normals, idx[c].normal_index);
            const float len = glm::length(vn);
            if (len > 0.f && std::isfinite(len)) {
              n = vn / len;
              ++corners_with_normals;
            } else {
              ++bad_normals;
            }
          }
          s.normals.push_back(n);
          if (keep_texcoords) {
            const int t = idx[c].texcoord_index;
            s.texcoords.push_back(t >= 0 ? glm::vec2(float(attrib.texcoords[2 * std::size_t(t)]),
                                                     float(attrib.texcoords[2 * std::size_t(t) + 1]))
                                         : glm::vec2(0.f));
          }
        }
        s.material_ids.push_back(material);
      }
      base += nv;
    }
  }
  s.has_vertex_normals = corners_with_normals > 0;
  const std::size_t corners = s.positions.size();
  if (s.has_vertex_normals && corners_with_normals < corners)
    s.warnings.push_back(
        fmt::format("{}: {} of {} triangle corners have no usable vertex normal "
                    "({} of zero or non-finite length); they get their face normal",
                    file, corners - corners_with_normals, corners, bad_normals));
}

}  // namespace

Scene load_obj(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::string text = read_text_file(path);
  const ObjTextFacts facts = check_obj_text(text, file);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;  // tinyobjloader's warnings are replaced by ours (with line numbers)
  MtlReader mtl(path.parent_path(), file, facts.mtllibs);
  bool ok = false;
  {
    std::istringstream in(std::move(text));
    // triangulate = false: tinyobjloader 2.0rc10 splits quads along the shorter diagonal and
    // ear-clips larger polygons; we fan-triangulate ourselves so triangle counts and order
    // follow the file exactly.
    ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &mtl, false);
  }
  if (!ok) {
    const std::string first = err.substr(0, err.find('\n'));
    throw InputError(fmt::format("{}: {}", file, first.empty() ? "cannot parse" : first));
  }

  Scene s;
  s.name = scene_name(path);
  std::error_code ec;
  s.source = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (s.source.empty()) s.source = file;
  s.source_vertices = attrib.vertices.size() / 3;
  add_material_warnings(s, file, facts, mtl, materials);
  const std::vector<std::uint32_t> scene_material = add_used_materials(s, shapes, materials, mtl);
  add_triangles(s, file, attrib, shapes, scene_material, facts.triangles);
  if (s.triangle_count() != facts.triangles)
    s.warnings.push_back(
        fmt::format("{}: read {} triangles, but the text has {} (after fan "
                    "triangulation)",
                    file, s.triangle_count(), facts.triangles));
  return s;
}

}  // namespace oqbench
