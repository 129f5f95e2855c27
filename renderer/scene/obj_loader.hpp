#pragma once
// Wavefront OBJ (+ MTL) scenes through tinyobjloader, `.obj.xz` read directly.
#include "renderer/core/scene.hpp"

#include <filesystem>

namespace oqbench {

// Loads an OBJ file (plain, or xz-compressed when the name ends in ".xz"):
// - every face fan-triangulated ((0,k,k+1) in file order), in file order, so triangle indices are
//   reproducible; per-corner normals from the file's vn where a corner has one (normalised),
//   else the triangle's face normal; texcoords kept when the file has any;
// - materials from the mtllib files (searched relative to the OBJ's folder), only those used,
//   in MTL order, plus oqbench::Material{} ("default") last for faces without a known material;
//   keys an MTL leaves out keep oqbench::Material's defaults;
// - a missing MTL file, a usemtl naming no defined material, a missing map_Kd texture: a warning
//   in Scene::warnings ("<file>:<line>: ..."), not an error;
// - bad input throws oqbench::InputError "<file>:<line>: <what>" (or "<file>: <what>" where no line
//   applies): missing/unreadable/corrupt file, zero or out-of-range index (absolute or relative),
//   NaN/inf/unparsable/out-of-float-range number, a face with fewer than 3 corners, a malformed
//   MTL line, a file without faces.
// name = file name without ".obj"/".obj.xz"; source = the absolute path.
Scene load_obj(const std::filesystem::path& path);

}  // namespace oqbench
