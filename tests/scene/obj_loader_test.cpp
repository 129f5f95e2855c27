// Loading good OBJ/MTL files from tests/data/scene.
#include "renderer/scene/obj_loader.hpp"

#include "scene/scene_checks.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace oqbench {
namespace {

std::filesystem::path data(const char* name) { return test::test_data_dir() / "scene" / name; }

bool any_warning_contains(const Scene& s, const std::string& text) {
  for (const std::string& w : s.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(ObjLoader, FanTriangulatesPolygonsInFileOrder) {
  const Scene s = load_obj(data("polygons.obj"));
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_EQ(s.name, "polygons");
  EXPECT_TRUE(std::filesystem::path(s.source).is_absolute());
  EXPECT_EQ(s.triangle_count(), 9u);
  EXPECT_EQ(s.source_vertices, 15u);
  // Quad 1 2 3 4 -> (1,2,3), (1,3,4); the hexagon's last triangle is (10,14,15).
  EXPECT_EQ(s.corner(0, 0), glm::vec3(0, 0, 0));
  EXPECT_EQ(s.corner(1, 1), glm::vec3(1, 1, 0));
  EXPECT_EQ(s.corner(1, 2), glm::vec3(0, 1, 0));
  EXPECT_EQ(s.corner(2, 0), glm::vec3(2, 0, 0));
  EXPECT_EQ(s.corner(4, 2), glm::vec3(1.5f, 1, 0));
  EXPECT_EQ(s.corner(8, 0), glm::vec3(4, 0, 0));
  EXPECT_EQ(s.corner(8, 1), glm::vec3(4, 2, 0));
  EXPECT_EQ(s.corner(8, 2), glm::vec3(3.5f, 1, 0));
  // No vn: face normals (+z for these counter-clockwise faces), no texcoords, default material.
  EXPECT_FALSE(s.has_vertex_normals);
  EXPECT_TRUE(s.texcoords.empty());
  for (const glm::vec3& n : s.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_TRUE(s.warnings.empty());
  const SceneStats st = s.stats();
  EXPECT_EQ(st.bounds.lo, glm::vec3(0, 0, 0));
  EXPECT_EQ(st.bounds.hi, glm::vec3(5.5f, 2, 0));
}

TEST(ObjLoader, RelativeIndicesMatchAbsoluteOnes) {
  const Scene rel = load_obj(data("negative_indices.obj"));
  const Scene abs = load_obj(data("polygons.obj"));
  ASSERT_EQ(rel.triangle_count(), 6u);
  for (std::size_t i = 0; i < 3 * 5; ++i) EXPECT_EQ(rel.positions[i], abs.positions[i]) << i;
  // "f 1 -8 3" with 9 vertices so far: -8 is vertex 2.
  EXPECT_EQ(rel.corner(5, 0), glm::vec3(0, 0, 0));
  EXPECT_EQ(rel.corner(5, 1), glm::vec3(1, 0, 0));
  EXPECT_EQ(rel.corner(5, 2), glm::vec3(1, 1, 0));
}

TEST(ObjLoader, ReadsCrlfFilesAndTheirMtl) {
  std::ifstream in(data("crlf.obj"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(bytes.find("\r\n"), std::string::npos) << "crlf.obj lost its CRLF line endings";
  const Scene s = load_obj(data("crlf.obj"));
  EXPECT_EQ(s.triangle_count(), 2u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "red");  // no stray '\r' in names
  EXPECT_EQ(s.materials[0].kd, glm::vec3(0.8f, 0.1f, 0.1f));
  EXPECT_FLOAT_EQ(s.materials[0].ns, 10.f);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjLoader, KeepsFileNormalsNormalisedAndTexcoords) {
  const Scene s = load_obj(data("normals_texcoords.obj"));
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_TRUE(s.has_vertex_normals);
  EXPECT_EQ(s.normals[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(s.normals[1], glm::vec3(0, 0.6f, 0.8f));
  EXPECT_EQ(s.normals[4], glm::vec3(0, 0, 1));  // 4//3
  ASSERT_EQ(s.texcoords.size(), 6u);
  EXPECT_EQ(s.texcoords[1], glm::vec2(1, 0));
  EXPECT_EQ(s.texcoords[2], glm::vec2(0, 1));
  EXPECT_EQ(s.texcoords[3], glm::vec2(0, 0));  // v//vn corners have none
  EXPECT_LT(test::max_normal_error(s), 1e-6f);
}

TEST(ObjLoader, MapsEveryMaterialKey) {
  const Scene s = load_obj(data("materials.obj"));
  ASSERT_TRUE(test::well_formed(s));
  // Used materials in MTL order ("unused" dropped), then the default for the first face.
  ASSERT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.materials[0].name, "full");
  EXPECT_EQ(s.materials[1].name, "tr_only");
  EXPECT_EQ(s.materials[2].name, "glass");
  EXPECT_EQ(s.materials[3].name, "default");
  EXPECT_EQ(s.material_ids, (std::vector<std::uint32_t>{3, 0, 1, 2, 0}));
  const Material& f = s.materials[0];
  EXPECT_EQ(f.ka, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(f.kd, glm::vec3(0.4f, 0.5f, 0.6f));
  EXPECT_EQ(f.ks, glm::vec3(0.7f, 0.8f, 0.9f));
  EXPECT_EQ(f.ke, glm::vec3(1, 2, 3));
  EXPECT_EQ(f.tf, glm::vec3(0.25f, 0.5f, 0.75f));
  EXPECT_FLOAT_EQ(f.ns, 96.f);
  EXPECT_FLOAT_EQ(f.ni, 1.33f);
  EXPECT_FLOAT_EQ(f.d, 0.75f);
  EXPECT_EQ(f.illum, 3);
  const std::filesystem::path tex = f.diffuse_texture;
  EXPECT_TRUE(tex.is_absolute());
  EXPECT_TRUE(std::filesystem::equivalent(tex, data("textures/checker.ppm")));
  // Tr only: d = 1 - Tr; one Kd number means grey; keys left out keep the defaults.
  const Material& t = s.materials[1];
  EXPECT_FLOAT_EQ(t.d, 0.7f);
  EXPECT_EQ(t.kd, glm::vec3(0.5f));
  EXPECT_EQ(t.tf, Material{}.tf);
  EXPECT_EQ(t.illum, Material{}.illum);
  EXPECT_EQ(t.ks, Material{}.ks);
  EXPECT_TRUE(t.diffuse_texture.empty());
  // d wins over Tr; "Tf 0.9" is 0.9 for r, g and b.
  const Material& g = s.materials[2];
  EXPECT_FLOAT_EQ(g.d, 0.1f);
  EXPECT_EQ(g.tf, glm::vec3(0.9f));
  EXPECT_FLOAT_EQ(g.ni, 1.5f);
  EXPECT_EQ(g.illum, 7);
  EXPECT_EQ(g.kd, glm::vec3(0.f));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjLoader, MissingMtlGivesTheDefaultMaterialAndAWarning) {
  const Scene s = load_obj(data("missing_mtl.obj"));
  EXPECT_EQ(s.triangle_count(), 1u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_TRUE(any_warning_contains(s, "missing_mtl.obj:2: material library 'does_not_exist.mtl' not found"));
  EXPECT_TRUE(any_warning_contains(s, "missing_mtl.obj:6: usemtl 'red'"));
}

TEST(ObjLoader, PartialMtlWarnsForUndefinedMaterialsAndMissingTextures) {
  const Scene s = load_obj(data("partial.obj"));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "red");
  EXPECT_EQ(s.materials[0].kd, glm::vec3(0.9f, 0.1f, 0.1f));
  EXPECT_EQ(s.materials[0].illum, Material{}.illum);
  EXPECT_TRUE(s.materials[0].diffuse_texture.empty());
  EXPECT_EQ(s.materials[1].name, "default");
  EXPECT_EQ(s.material_ids, (std::vector<std::uint32_t>{0, 1, 0}));
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_TRUE(any_warning_contains(s, "partial.obj:9: usemtl 'blue' names no material"));
  EXPECT_TRUE(any_warning_contains(s, "partial.mtl:3: map_Kd 'no_such_texture.png' not found"));
}

TEST(ObjLoader, ReadsXzCompressedFilesDirectly) {
  const Scene xz = load_obj(data("small.obj.xz"));
  const Scene plain = load_obj(data("small.obj"));
  EXPECT_EQ(xz.name, "small");
  EXPECT_EQ(xz.triangle_count(), 4u);
  EXPECT_EQ(xz.positions, plain.positions);
  EXPECT_EQ(xz.normals, plain.normals);
  // The tetrahedron is closed and wound outwards.
  EXPECT_EQ(test::open_edges(xz, 0, 4), 0u);
  for (std::size_t t = 0; t < 4; ++t) {
    const glm::vec3 centroid = (xz.corner(t, 0) + xz.corner(t, 1) + xz.corner(t, 2)) / 3.f;
    EXPECT_GT(glm::dot(xz.normals[3 * t], centroid - glm::vec3(0.25f)), 0.f);
  }
}

}  // namespace
}  // namespace oqbench
