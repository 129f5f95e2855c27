// Fuzz target "obj": the OBJ/MTL reader (renderer/scene/obj_loader), plain and xz-compressed.
// Input: an OBJ text, optionally followed by a line "%%mtl" and an MTL text (written beside the
// OBJ as s.mtl, so "mtllib s.mtl" finds it). When the input starts with the xz magic bytes it is
// written as s.obj.xz instead (the MTL split does not apply), so the decoder sees it.
// What must hold for every input: either an oqbench::InputError, or a Scene whose arrays agree
// (3 corners a triangle, a valid material id each, finite positions, unit normals, finite
// material values) and on which the BVH builder gives a tree holding every triangle once.
#include "fuzz/fuzz_support.hpp"
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/scene/obj_loader.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <vector>

namespace {

void require(bool ok, const char* what) { oqbench::fuzz::require(ok, "obj", what); }

using oqbench::fuzz::finite;

void check_scene(const oqbench::Scene& s) {
  const std::size_t n = s.triangle_count();
  require(n > 0, "a scene without triangles was accepted");
  require(s.positions.size() == 3 * n, "3 positions per triangle");
  require(s.normals.size() == 3 * n, "3 normals per triangle");
  require(s.texcoords.empty() || s.texcoords.size() == 3 * n, "no or 3 texcoords per triangle");
  require(!s.materials.empty(), "at least one material");
  for (std::uint32_t m : s.material_ids) require(m < s.materials.size(), "material id in range");
  for (const glm::vec3& p : s.positions) require(finite(p), "finite positions");
  for (const glm::vec3& v : s.normals) {
    require(finite(v), "finite normals");
    require(std::abs(glm::length(v) - 1.f) < 1e-3f, "unit normals");
  }
  for (const glm::vec2& t : s.texcoords) require(std::isfinite(t.x) && std::isfinite(t.y), "finite texcoords");
  for (const oqbench::Material& m : s.materials) {
    require(finite(m.ka) && finite(m.kd) && finite(m.ks) && finite(m.ke) && finite(m.tf), "finite colours");
    require(std::isfinite(m.ns) && std::isfinite(m.ni) && std::isfinite(m.d), "finite ns, ni, d");
  }
  const oqbench::Bvh bvh = oqbench::Bvh::build(s);
  require(bvh.triangle_indices().size() == n, "the BVH holds every triangle");
  std::vector<char> seen(n, 0);
  for (std::uint32_t t : bvh.triangle_indices()) {
    require(t < n && !seen[t], "the BVH holds every triangle once");
    seen[t] = 1;
  }
  for (const oqbench::BvhNode& node : bvh.nodes()) {
    if (!node.leaf()) continue;
    for (std::uint32_t k = node.first; k <= node.last; ++k) {
      const std::uint32_t t = bvh.triangle_indices()[k];
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 p = s.corner(t, c);
        require(p.x >= node.lo.x && p.y >= node.lo.y && p.z >= node.lo.z && p.x <= node.hi.x && p.y <= node.hi.y &&
                    p.z <= node.hi.z,
                "a leaf's box holds its triangles");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = oqbench::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::filesystem::path obj;
  std::error_code ec;
  std::filesystem::remove(fz::scratch_dir() / "s.mtl", ec);
  if (input.substr(0, 6) == std::string_view("\xFD"
                                             "7zXZ\0",
                                             6)) {
    obj = fz::write_scratch("s.obj.xz", input);
  } else {
    const std::vector<std::string_view> parts = fz::split_parts(input, "%%mtl", 2);
    obj = fz::write_scratch("s.obj", parts[0]);
    if (parts.size() > 1) fz::write_scratch("s.mtl", parts[1]);
  }
  try {
    check_scene(oqbench::load_obj(obj));
  } catch (const oqbench::InputError&) {
    // a one-line error for the user: what bad input must give
  }
  std::filesystem::remove(obj, ec);
  return 0;
}
