// The real third-party scenes in ../shared/scenes (skipped where absent): triangle, vertex and
// degenerate counts, bounds and materials against the folder's README.txt and SOURCE.txt files.
#include "renderer/scene/obj_loader.hpp"

#include "scene/scene_checks.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace oqbench {
namespace {

std::filesystem::path scene_file(const char* relative) { return test::shared_scenes_dir() / relative; }

// Bounds as SOURCE.txt prints them (about 6 significant digits).
void expect_bounds(const Bounds& b, glm::vec3 lo, glm::vec3 hi) {
  const float tol = 1e-5f * glm::length(hi - lo);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.lo[k], lo[k], tol) << "axis " << k;
    EXPECT_NEAR(b.hi[k], hi[k], tol) << "axis " << k;
  }
}

TEST(RealScenes, Sibenik) {
  const auto path = scene_file("sibenik/sibenik.obj");
  OQ_REQUIRE_FILE(path);
  const Scene s = load_obj(path);
  ASSERT_TRUE(test::well_formed(s));
  const SceneStats st = s.stats();
  EXPECT_EQ(s.name, "sibenik");
  EXPECT_EQ(st.triangles, 73564u);
  EXPECT_EQ(st.vertices, 40259u);
  // SOURCE.txt counts 11 zero-area triangles from the decimal values; 3 of them are no longer
  // exactly collinear once rounded to float, which is what Scene::stats() counts.
  EXPECT_EQ(st.degenerate_triangles, 8u);
  expect_bounds(st.bounds, {-20.1411f, -15.3123f, -8.4968f}, {20.1411f, 15.3f, 8.4968f});
  EXPECT_TRUE(st.has_vertex_normals);
  EXPECT_EQ(s.texcoords.size(), s.positions.size());
  EXPECT_LT(test::max_normal_error(s), 1e-5f);
  // 15 defined, 14 used, all defined: no default material, no warnings.
  EXPECT_EQ(st.materials, 14u);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  // The stained glass: red by d 0.8, the others by illum 4 with a coloured Tf.
  const Material& red = s.materials.at(test::material_id(s, "staklo_crveno"));
  EXPECT_FLOAT_EQ(red.d, 0.8f);
  const Material& green = s.materials.at(test::material_id(s, "staklo_zeleno"));
  EXPECT_EQ(green.illum, 4);
  EXPECT_NEAR(green.tf.y, 0.631f, 1e-3f);
  std::size_t red_tris = 0, transparent = 0;
  for (std::uint32_t m : s.material_ids) {
    red_tris += s.materials[m].name == "staklo_crveno";
    transparent += s.materials[m].d < 1.f || s.materials[m].illum == 4;
  }
  EXPECT_EQ(red_tris, 481u);
  EXPECT_EQ(transparent, 481u + 240 + 240 + 80);
  // Textures resolved next to the MTL.
  const Material& wall = s.materials.at(test::material_id(s, "kamen_zid"));
  EXPECT_EQ(std::filesystem::path(wall.diffuse_texture).filename(), "kamen.png");
  EXPECT_TRUE(std::filesystem::exists(wall.diffuse_texture));
}

TEST(RealScenes, Sibenik75k) {
  const auto path = scene_file("sibenik/sibenik_75284.obj");
  OQ_REQUIRE_FILE(path);
  const Scene s = load_obj(path);
  const SceneStats st = s.stats();
  EXPECT_EQ(st.triangles, 75284u);
  EXPECT_EQ(st.vertices, 40981u);
  EXPECT_FALSE(st.has_vertex_normals);
  expect_bounds(st.bounds, {-20.1411f, -15.3123f, -8.4968f}, {20.1411f, 15.3f, 8.4968f});
  EXPECT_EQ(st.materials, 14u);
}

TEST(RealScenes, ConferenceFromXz) {
  const auto path = scene_file("conference/conference.obj.xz");
  OQ_REQUIRE_FILE(path);
  const auto t0 = std::chrono::steady_clock::now();
  const Scene s = load_obj(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("load_seconds", std::to_string(seconds));
  const SceneStats st = s.stats();
  EXPECT_EQ(s.name, "conference");
  EXPECT_EQ(st.triangles, 331179u);
  EXPECT_EQ(st.vertices, 194399u);
  EXPECT_EQ(st.degenerate_triangles, 53627u);  // SOURCE.txt: 52,670 repeated + 957 collinear
  expect_bounds(st.bounds, {-1020.13f, -2.7924f, -1055.66f}, {1685.81f, 650.293f, 668.489f});
  EXPECT_FALSE(st.has_vertex_normals);
  ASSERT_EQ(st.materials, 1u);  // no usemtl at all: the default material, and no warning
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_LT(test::max_normal_error(s), 1e-5f);
}

struct CornellCase {
  const char* file;
  std::size_t triangles;
  std::size_t materials;  // used, plus the default where a used one is undefined
  float max_y;
};

TEST(RealScenes, CornellBoxes) {
  const CornellCase cases[] = {
      {"CornellBox-Original.obj", 36, 8, 1.99f},       {"CornellBox-Mirror.obj", 36, 8, 1.99f},
      {"CornellBox-Sphere.obj", 2188, 8, 1.59f},       {"CornellBox-Water.obj", 7088, 9, 1.59f},
      {"CornellBox-Glossy.obj", 1112, 8, 1.59f},       {"CornellBox-Empty-CO.obj", 12, 6, 1.99f},
      {"CornellBox-Empty-RG.obj", 12, 6, 1.99f},       {"CornellBox-Empty-White.obj", 12, 6, 1.99f},
      {"CornellBox-Empty-Squashed.obj", 12, 6, 1.59f},
  };
  for (const CornellCase& c : cases) {
    SCOPED_TRACE(c.file);
    const auto path = test::shared_scenes_dir() / "cornell_box" / c.file;
    OQ_REQUIRE_FILE(path);
    const Scene s = load_obj(path);
    ASSERT_TRUE(test::well_formed(s));
    const SceneStats st = s.stats();
    EXPECT_EQ(st.triangles, c.triangles);
    EXPECT_EQ(st.materials, c.materials);
    EXPECT_NEAR(st.bounds.hi.y, c.max_y, 1e-4f);
    EXPECT_NEAR(st.bounds.lo.x, -1.02f, 1e-4f);
    EXPECT_NEAR(st.bounds.lo.z, -1.04f, 1e-4f);
  }
  // Glossy uses "light" without defining it: the default material and a warning naming it.
  const auto glossy = test::shared_scenes_dir() / "cornell_box/CornellBox-Glossy.obj";
  const Scene g = load_obj(glossy);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("usemtl 'light' names no material"), std::string::npos) << g.warnings[0];
  // Mirror and glass where SOURCE.txt says.
  const Scene m = load_obj(test::shared_scenes_dir() / "cornell_box/CornellBox-Mirror.obj");
  EXPECT_EQ(m.materials.at(test::material_id(m, "tallBox")).illum, 5);
  EXPECT_FLOAT_EQ(m.materials.at(test::material_id(m, "tallBox")).ks.x, 0.95f);
  const Scene sp = load_obj(test::shared_scenes_dir() / "cornell_box/CornellBox-Sphere.obj");
  const Material& glass = sp.materials.at(test::material_id(sp, "rightSphere"));
  EXPECT_EQ(glass.illum, 7);
  EXPECT_FLOAT_EQ(glass.ni, 2.5f);
  EXPECT_EQ(glass.tf, glm::vec3(0.1f));
  const Scene light = load_obj(test::shared_scenes_dir() / "cornell_box/CornellBox-Original.obj");
  EXPECT_EQ(light.materials.at(test::material_id(light, "light")).ke, glm::vec3(17.f, 12.f, 4.f));
}

TEST(RealScenes, DabrovicSponza) {
  const auto path = scene_file("dabrovic_sponza/sponza.obj");
  OQ_REQUIRE_FILE(path);
  const Scene s = load_obj(path);
  const SceneStats st = s.stats();
  EXPECT_EQ(st.triangles, 66454u);
  EXPECT_EQ(st.vertices, 39999u);
  EXPECT_EQ(st.degenerate_triangles, 1u);
  expect_bounds(st.bounds, {-17.4028f, -0.906689f, -7.79851f}, {17.4172f, 15.6533f, 7.80149f});
  EXPECT_TRUE(st.has_vertex_normals);
  EXPECT_LT(test::max_normal_error(s), 1e-5f);
}

TEST(RealScenes, StanfordBunny) {
  const auto path = scene_file("stanford_bunny/stanford-bunny.obj");
  OQ_REQUIRE_FILE(path);
  const SceneStats st = load_obj(path).stats();
  EXPECT_EQ(st.triangles, 69451u);
  EXPECT_EQ(st.vertices, 35947u);
  EXPECT_EQ(st.degenerate_triangles, 0u);
  expect_bounds(st.bounds, {-0.09469f, 0.032987f, -0.061874f}, {0.061009f, 0.187321f, 0.0588f});
}

}  // namespace
}  // namespace oqbench
