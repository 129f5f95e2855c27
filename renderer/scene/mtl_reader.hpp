#pragma once
// MTL files for tinyobjloader: a MaterialReader that resolves `mtllib` names against the OBJ's
// folder, checks each MTL's text first (one-line errors "<mtl>:<line>: ..."), notes which keys
// every material sets (tinyobjloader cannot tell "Tf 0 0 0" from no Tf, and reads "Kd 0.5" as
// (0.5, 0, 0)), and maps the result onto oqbench::Material. Internal to the OBJ loader.
#include "renderer/core/scene.hpp"
#include "renderer/scene/obj_text_check.hpp"

#include <tiny_obj_loader.h>

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace oqbench {

// What an MTL file says about one material beyond tinyobjloader's values.
struct MtlMaterialFacts {
  std::filesystem::path file;  // the MTL file that defines it
  std::size_t line = 0;        // its newmtl line
  // Keys present; for colours also whether one number was given for r, g and b.
  bool ka = false, kd = false, ks = false, ke = false, tf = false;
  bool ka1 = false, kd1 = false, ks1 = false, ke1 = false, tf1 = false;
  bool ns = false, ni = false, d = false, tr = false, illum = false;
  std::size_t map_kd_line = 0;  // 0: no map_Kd
};

class MtlReader : public tinyobj::MaterialReader {
 public:
  // `obj_file` and `mtllib_lines` (the mtllib lines of the OBJ, from check_obj_text) name the
  // line that asked for an unreadable MTL file in the error.
  MtlReader(std::filesystem::path obj_folder, std::string obj_file, std::vector<ObjTextFacts::NamedLine> mtllib_lines)
      : folder_(std::move(obj_folder)), obj_file_(std::move(obj_file)), mtllibs_(std::move(mtllib_lines)) {}

  // Called by tinyobj::LoadObj for each mtllib name. A missing file returns false (the caller
  // warns); an unreadable or malformed one throws oqbench::InputError.
  bool operator()(const std::string& mtl_name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* warn, std::string* err) override;

  // mtllib names that named no existing file, and where they were looked for.
  const std::vector<std::string>& missing() const { return missing_; }
  std::filesystem::path resolve(const std::string& mtl_name) const;
  // The facts of a material by name (the first definition wins, as in tinyobjloader); null if
  // no MTL defined it.
  const MtlMaterialFacts* facts(const std::string& material_name) const;

 private:
  std::filesystem::path folder_;
  std::string obj_file_;
  std::vector<ObjTextFacts::NamedLine> mtllibs_;
  std::vector<std::string> missing_;
  std::map<std::string, MtlMaterialFacts> facts_;
};

// The oqbench::Material for a tinyobjloader material: keys the MTL does not set keep oqbench::Material's
// defaults; d wins over Tr (d = 1 - Tr otherwise); map_Kd becomes an absolute path, or is dropped
// with a warning when the file does not exist.
Material to_material(const tinyobj::material_t& m, const MtlMaterialFacts* facts, std::vector<std::string>& warnings);

}  // namespace oqbench
