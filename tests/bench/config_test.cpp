#include "bench/config.hpp"
#include "renderer/core/errors.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace oqbench {
namespace {

namespace fs = std::filesystem;

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "oqbench-test-config";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const fs::path& p, const std::vector<std::string>& sets = {}) {
  try {
    load_config(p, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsWhenEmpty) {
  const BenchConfig c = load_config(write_config("empty.toml", ""), {});
  EXPECT_EQ(c.scene.path, "builtin:default-room");
  EXPECT_EQ(c.scene.name, "default-room");
  EXPECT_EQ(c.render.width, 1024);
  EXPECT_EQ(c.render.height, 768);
  EXPECT_TRUE(c.run.validate);
  EXPECT_FALSE(c.run.images);
  EXPECT_EQ(c.run.ray_types,
            (std::vector<RayType>{RayType::primary, RayType::shadow, RayType::reflection, RayType::refraction}));
  EXPECT_FALSE(c.run.ray_types_explicit);
  EXPECT_EQ(c.render.max_depth, 3);
  EXPECT_EQ(c.name, "empty");
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const auto p = write_config("unknown.toml", "[render]\nwidth = 64\nhieght = 48\n");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("unknown.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("render.hieght"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(Config, UnknownSectionIsAnError) {
  const std::string e = error_of(write_config("section.toml", "[rendr]\nwidth = 64\n"));
  EXPECT_NE(e.find("rendr"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown section"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesKey) {
  const std::string e = error_of(write_config("type.toml", "[render]\nwidth = \"wide\"\n"));
  EXPECT_NE(e.find("type.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("render.width"), std::string::npos) << e;
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
}

TEST(Config, OutOfRangeAndBadRayType) {
  EXPECT_NE(error_of(write_config("range.toml", "[render]\nwidth = 0\n")).find("out of range"), std::string::npos);
  const std::string e = error_of(write_config("ray.toml", "[run]\nray_types = [\"primary\", \"ambient\"]\n"));
  EXPECT_NE(e.find("run.ray_types"), std::string::npos) << e;
  EXPECT_NE(e.find("ambient"), std::string::npos) << e;
}

TEST(Config, ApproximateRenderSettingsAndTheReference) {
  const BenchConfig d = load_config(write_config("empty.toml", ""), {});
  EXPECT_EQ(d.render.ray_offset_scale, 1.f);
  EXPECT_EQ(d.render.resolution_scale, 1.0);
  EXPECT_EQ(d.render.reconstruction, Reconstruction::Bilinear);
  EXPECT_TRUE(d.run.deep_reference);
  EXPECT_EQ(d.run.reference_depth, 8);
  const BenchConfig c = load_config(write_config("approx.toml", R"([render]
ray_offset_scale = 0
resolution_scale = 0.5
reconstruction = "nearest"
[run]
deep_reference = false
reference_depth = 12
)"),
                                    {});
  EXPECT_EQ(c.render.ray_offset_scale, 0.f);
  EXPECT_EQ(c.render.resolution_scale, 0.5);
  EXPECT_EQ(c.render.reconstruction, Reconstruction::Nearest);
  EXPECT_FALSE(c.run.deep_reference);
  EXPECT_EQ(c.run.reference_depth, 12);
  EXPECT_NE(error_of(write_config("o.toml", "[render]\nray_offset_scale = -1\n")).find("render.ray_offset_scale"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("r.toml", "[render]\nresolution_scale = 0\n")).find("render.resolution_scale"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("r2.toml", "[render]\nresolution_scale = 1.5\n")).find("must be within (0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("k.toml", "[render]\nreconstruction = \"cubic\"\n")).find("render.reconstruction"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("d.toml", "[run]\nreference_depth = 17\n")).find("run.reference_depth"),
            std::string::npos);
}

TEST(Config, SyntaxErrorHasLine) {
  const std::string e = error_of(write_config("syntax.toml", "[render]\nwidth = = 3\n"));
  EXPECT_NE(e.find("syntax.toml:2:"), std::string::npos) << e;
}

TEST(Config, OverridesParseAsTomlOrString) {
  const auto p = write_config("over.toml", "[render]\nwidth = 64\n");
  const BenchConfig c =
      load_config(p, {"render.width=32", "run.methods=[\"truth\"]", "scene.path=foo/bar.obj", "run.validate=false"});
  EXPECT_EQ(c.render.width, 32);
  EXPECT_EQ(c.run.methods, std::vector<std::string>{"truth"});
  EXPECT_FALSE(c.run.validate);
  EXPECT_EQ(c.scene.path, "foo/bar.obj");
  EXPECT_EQ(c.scene.resolved, fs::weakly_canonical(p.parent_path() / "foo/bar.obj"));
  EXPECT_EQ(c.scene.name, "bar");
}

TEST(Config, BadOverrides) {
  const auto p = write_config("over2.toml", "");
  EXPECT_NE(error_of(p, {"render.width"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_of(p, {"width=3"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_of(p, {"render.width=abc"}).find("render.width"), std::string::npos);
}

TEST(Config, ScenesPrefixUsesScenesDir) {
  const auto p = write_config("scenes.toml", "[scene]\npath = \"scenes:sibenik/sibenik.obj\"\n");
  const BenchConfig c = load_config(p, {}, "/data/my-scenes");
  EXPECT_EQ(c.scene.resolved, fs::path("/data/my-scenes/sibenik/sibenik.obj"));
  EXPECT_EQ(c.scene.name, "sibenik");
}

TEST(Config, XzSceneName) {
  const BenchConfig c = load_config(write_config("xz.toml", "[scene]\npath = \"/x/conference.obj.xz\"\n"), {});
  EXPECT_EQ(c.scene.name, "conference");
}

}  // namespace
}  // namespace oqbench

namespace oqbench {
namespace {
TEST(Config, ReferenceSection) {
  const auto p = write_config("ref.toml", "[reference]\nembree_robust = false\ntruth_max_leaf_triangles = 4\n");
  const BenchConfig c = load_config(p, {});
  EXPECT_FALSE(c.reference.embree_robust);
  EXPECT_EQ(c.reference.truth_bvh.max_leaf_triangles, 4);
  EXPECT_EQ(c.reference.gl_max_leaf_triangles, 0);  // the GL kernels' defaults
  EXPECT_TRUE(c.reference.gl_count_work);
  const BenchConfig g =
      load_config(write_config("gl.toml", "[reference]\ngl_max_leaf_triangles = 8\ngl_count_work = false\n"), {});
  EXPECT_EQ(g.reference.gl_max_leaf_triangles, 8);
  EXPECT_FALSE(g.reference.gl_count_work);
  EXPECT_NE(error_of(write_config("ref3.toml", "[reference]\ngl_max_leaf_triangles = -1\n"))
                .find("reference.gl_max_leaf_triangles"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("ref2.toml", "[reference]\nrobust = false\n")).find("reference.robust"),
            std::string::npos);
}
TEST(Config, OqKeysAreCheckedEvenWithoutTheOqMethod) {
  const std::string e = error_of(write_config("oqk.toml", "[run]\nmethods = [\"truth\"]\n[oq]\nsph_dpth = 3\n"));
  EXPECT_NE(e.find("oq.sph_dpth"), std::string::npos) << e;
}
}  // namespace
}  // namespace oqbench

namespace oqbench {
namespace {
// Every error of a config is found when it is read, before its scene is: the scene file here does
// not exist, so a check made once it is loaded would report that instead (or nothing, here).
TEST(Config, EveryErrorIsFoundBeforeTheSceneIsRead) {
  const std::string missing = "[scene]\npath = \"does-not-exist/scene.obj\"\n";
  // The error of `text` after the [scene] table: at line 4 of the file, naming `what`.
  const auto expect_error = [&](const std::string& name, const std::string& text, const std::string& what) {
    const std::string e = error_of(write_config(name, missing + text));
    EXPECT_NE(e.find(name + ":4:"), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  expect_error("c1.toml", "[camera]\nfvo = 30\n", ": camera.fvo: unknown key");
  expect_error("c2.toml", "[camera]\nradius = 0\ntype = \"orbit\"\n", ": camera.radius: must be > 0");
  expect_error("c3.toml", "[camera]\nradius = 1\n", ": camera.radius: unknown key");
  expect_error("s1.toml", "[shading]\nmin_throughput = 2\n", ": shading.min_throughput:");
  expect_error("s2.toml", "[shading.materials.glass]\nior = 0\n", ": shading.materials.glass.ior:");
  expect_error("m.toml", "[run]\nmethods = [\"nope\"]\n", ": run.methods: unknown method 'nope'");
  expect_error("g.toml", "[gl]\nbackend = \"vulkan\"\n", ": gl.backend:");
  expect_error("o.toml", "[oq]\nsph_depth = 99\n", ": oq.sph_depth:");
  const BenchConfig fine = load_config(write_config("fine.toml", missing + "[camera]\nfov = 30\n"), {});
  EXPECT_EQ(fine.camera.view.fov, 30.f);
}
}  // namespace
}  // namespace oqbench

namespace oqbench {
namespace {
// The OQ method's whole frame is run.frame_path, not a ray type; alone it needs no ray type.
TEST(Config, FramePathIsAKeyNotARayType) {
  EXPECT_FALSE(load_config(write_config("fp0.toml", ""), {}).run.frame_path);
  const BenchConfig c = load_config(write_config("fp1.toml", "[run]\nframe_path = true\n"), {});
  EXPECT_TRUE(c.run.frame_path);
  EXPECT_EQ(c.run.ray_types.size(), 4u);
  const std::string e = error_of(write_config("fp2.toml", "[run]\nray_types = [\"primary\", \"frame\"]\n"));
  EXPECT_NE(e.find("fp2.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("run.ray_types: 'frame' is not a ray type"), std::string::npos) << e;
  EXPECT_NE(e.find("run.frame_path = true"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  const BenchConfig only = load_config(write_config("fp3.toml", "[run]\nray_types = []\nframe_path = true\n"), {});
  EXPECT_TRUE(only.run.ray_types.empty());
  EXPECT_NE(error_of(write_config("fp4.toml", "[run]\nray_types = []\n")).find("at least one ray type"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("fp5.toml", "[run]\nframe_path = 1\n")).find("run.frame_path: expected a boolean"),
            std::string::npos);
}
}  // namespace
}  // namespace oqbench
