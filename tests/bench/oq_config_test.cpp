#include "bench/oq_config.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <string>

namespace oqbench::oq {
namespace {

OqParams parse(const std::string& text) {
  const toml::table doc = toml::parse(std::string_view(text), std::string_view("test.toml"));
  std::optional<ConfigTable> oq, gl;
  if (const toml::table* t = doc["oq"].as_table()) oq.emplace(*t, "oq", "test.toml");
  if (const toml::table* t = doc["gl"].as_table()) gl.emplace(*t, "gl", "test.toml");
  return parse_oq_config(oq ? &*oq : nullptr, gl ? &*gl : nullptr);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OqConfig, DefaultsWithoutTables) {
  const OqParams p = parse_oq_config(nullptr, nullptr);
  EXPECT_EQ(p.max_leaf_triangles, 16);
  EXPECT_EQ(p.sph_depth, 4);
  EXPECT_EQ(p.pairing.split, SplitCriterion::RelativeArea);
  EXPECT_TRUE(p.temporal_coherence);
  EXPECT_EQ(p.gl_backend, "auto");
  EXPECT_EQ(p.frame_reflections, 0);
  // The approximations default to exact.
  EXPECT_EQ(p.pairing.visibility_threshold, 0u);
  EXPECT_EQ(p.query_stride, 1);
  EXPECT_EQ(p.pairing.invisible_requery_interval, 1);
  EXPECT_TRUE(p.robust_numerics);
  EXPECT_EQ(p.frame_depth, FrameDepth::Auto);
}

TEST(OqConfig, ReadsEveryKey) {
  const OqParams p = parse(R"(
[oq]
max_leaf_triangles = 32
bvh_bins = 16
sph_depth = 5
min_patch_pixels = 64
split = "first_sph"
temporal_coherence = false
requery_probability = 1
query_batch = 128
seed = 9
frame_reflections = 3
visibility_threshold = 4
query_stride = 2
invisible_requery_interval = 8
robust_numerics = false
frame_depth = "depth16"
[gl]
backend = "osmesa"
device = 1
debug = true
)");
  EXPECT_EQ(p.max_leaf_triangles, 32);
  EXPECT_EQ(p.bvh_bins, 16);
  EXPECT_EQ(p.sph_depth, 5);
  EXPECT_EQ(p.min_patch_pixels, 64);
  EXPECT_EQ(p.pairing.split, SplitCriterion::FirstSph);
  EXPECT_FALSE(p.temporal_coherence);
  EXPECT_EQ(p.pairing.requery_probability, 1.0);
  EXPECT_EQ(p.pairing.query_batch, 128);
  EXPECT_EQ(p.pairing.seed, 9u);
  EXPECT_EQ(p.frame_reflections, 3);
  EXPECT_EQ(p.pairing.visibility_threshold, 4u);
  EXPECT_EQ(p.query_stride, 2);
  EXPECT_EQ(p.pairing.invisible_requery_interval, 8);
  EXPECT_FALSE(p.robust_numerics);
  EXPECT_EQ(p.frame_depth, FrameDepth::Depth16);
  EXPECT_EQ(p.gl_backend, "osmesa");
  EXPECT_EQ(p.gl_device, 1);
  EXPECT_TRUE(p.gl_debug);
}

TEST(OqConfig, OneLineErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("[oq]\nsplit = \"area\"\n"),
            "test.toml:2:9: oq.split: 'area' is not one of: relative_area, first_sph");
  EXPECT_NE(error_of("[oq]\nmax_leaf_triangles = 0\n").find("test.toml:2:22: oq.max_leaf_triangles:"),
            std::string::npos);
  EXPECT_NE(error_of("[oq]\nrequery_probability = 1.5\n").find("oq.requery_probability: must be within [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of("[oq]\nframe_reflections = -1\n").find("test.toml:2:21: oq.frame_reflections:"),
            std::string::npos);
  EXPECT_NE(error_of("[oq]\nquery_stride = 0\n").find("test.toml:2:16: oq.query_stride:"), std::string::npos);
  EXPECT_NE(error_of("[oq]\ninvisible_requery_interval = 0\n").find("oq.invisible_requery_interval:"),
            std::string::npos);
  EXPECT_NE(error_of("[oq]\nvisibility_threshold = -1\n").find("oq.visibility_threshold:"), std::string::npos);
  EXPECT_NE(error_of("[oq]\nsph_depth = 40\n").find("oq.sph_depth"), std::string::npos);
  EXPECT_NE(error_of("[oq]\nleaf_size = 4\n").find("test.toml:2:13: oq.leaf_size: unknown key"), std::string::npos);
  EXPECT_NE(error_of("[gl]\nbackend = \"glx\"\n").find("gl.backend: 'glx' is not one of"), std::string::npos);
  EXPECT_NE(error_of("[gl]\nvsync = true\n").find("gl.vsync: unknown key"), std::string::npos);
  EXPECT_NE(error_of("[oq]\ntemporal_coherence = 1\n").find("expected a boolean"), std::string::npos);
}

}  // namespace
}  // namespace oqbench::oq
