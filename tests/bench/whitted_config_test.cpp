// The [shading] section: environment, min_throughput and per-material overrides.
#include "bench/whitted_config.hpp"

#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

Scene room() {
  DefaultRoomParams p;
  p.object_triangles = 100;
  return make_default_room(p);
}

ShadingConfig parse(const std::string& text, const Scene& scene) {
  const toml::table doc = toml::parse(text, std::string_view("test.toml"));
  const toml::table* t = doc["shading"].as_table();
  const toml::table empty;
  ConfigTable table(t ? *t : empty, "shading", "test.toml");
  const ShadingConfig c = parse_shading_config(table);
  check_shading_materials(c, scene);
  return c;
}

std::string error_of(const std::string& text, const Scene& scene) {
  try {
    parse(text, scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WhittedConfig, Defaults) {
  const ShadingConfig c = parse("", room());
  EXPECT_EQ(c.environment, kBackground);
  EXPECT_FLOAT_EQ(c.min_throughput, 1e-3f);
  EXPECT_TRUE(c.refract_exits);  // refraction = "front_and_back": exact
  EXPECT_TRUE(c.materials.empty());
}

TEST(WhittedConfig, OverridesReachTheOptics) {
  const Scene s = room();
  const ShadingConfig c = parse(R"(
[shading]
environment = [0.8, 0.85, 1.0]
min_throughput = 0.01
[shading.materials.glass]
transmission = 0.5
ior = 1.33
[shading.materials.wall-back]
mirror = [0.2, 0.3, 0.4]
fresnel = false
direct = 0.5
)",
                                s);
  EXPECT_EQ(c.environment, glm::vec3(0.8f, 0.85f, 1.f));
  EXPECT_FLOAT_EQ(c.min_throughput, 0.01f);
  ASSERT_EQ(c.materials.size(), 2u);
  const std::vector<OpticalProperties> o = scene_optics(s, c);
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    const std::string& n = s.materials[i].name;
    if (n == "glass") {
      EXPECT_EQ(o[i].transmission, glm::vec3(0.5f));
      EXPECT_FLOAT_EQ(o[i].ior, 1.33f);
      EXPECT_TRUE(o[i].fresnel);  // from the MTL mapping
    } else if (n == "wall-back") {
      EXPECT_EQ(o[i].mirror, glm::vec3(0.2f, 0.3f, 0.4f));
      EXPECT_TRUE(o[i].reflective);
      EXPECT_FLOAT_EQ(o[i].direct, 0.5f);
    } else if (n == "mirror") {
      EXPECT_EQ(o[i].mirror, glm::vec3(0.9f));  // not overridden
    }
  }
}

TEST(WhittedConfig, ErrorsNameTheKey) {
  const Scene s = room();
  const std::string unknown = error_of("[shading.materials.glas]\nior = 1.5\n", s);
  EXPECT_NE(unknown.find("test.toml:1:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("shading.materials.glas"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("glass"), std::string::npos) << "lists the scene's materials: " << unknown;
  const std::string range = error_of("[shading.materials.glass]\ntransmission = 1.5\n", s);
  EXPECT_NE(range.find("test.toml:2:"), std::string::npos) << range;
  EXPECT_NE(range.find("shading.materials.glass.transmission"), std::string::npos) << range;
  const std::string type = error_of("[shading.materials.glass]\nmirror = \"shiny\"\n", s);
  EXPECT_NE(type.find("shading.materials.glass.mirror: expected a number or an array of 3 numbers"), std::string::npos)
      << type;
  const std::string ior = error_of("[shading.materials.glass]\nior = 0\n", s);
  EXPECT_NE(ior.find("shading.materials.glass.ior"), std::string::npos) << ior;
  const std::string key = error_of("[shading.materials.glass]\nopacity = 1\n", s);
  EXPECT_NE(key.find("shading.materials.glass.opacity: unknown key"), std::string::npos) << key;
  const std::string top = error_of("[shading]\nmax_depth = 3\n", s);
  EXPECT_NE(top.find("shading.max_depth: unknown key"), std::string::npos) << top;
  const std::string thr = error_of("[shading]\nmin_throughput = 1.0\n", s);
  EXPECT_NE(thr.find("shading.min_throughput"), std::string::npos) << thr;
  const std::string faces = error_of("[shading]\nrefraction = \"back_only\"\n", s);
  EXPECT_NE(faces.find("shading.refraction: 'back_only': expected"), std::string::npos) << faces;
  EXPECT_FALSE(parse("[shading]\nrefraction = \"front_only\"\n", s).refract_exits);
  const std::string env = error_of("[shading]\nenvironment = [1, -1, 0]\n", s);
  EXPECT_NE(env.find("shading.environment"), std::string::npos) << env;
}

}  // namespace
}  // namespace oqbench
