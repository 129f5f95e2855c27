// The shipped scene configs look at their scenes: traced with embree-single at a small resolution,
// almost every primary ray of every checked frame hits geometry (an interior view), and the
// Aila-Laine views need their frame mapping (without it Sibenik's views are above the roof).
// Skipped when the scenes are not there.
#include "bench/camera_build.hpp"
#include "bench/config.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/scene/obj_loader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace oqbench {
namespace {

constexpr int kW = 128, kH = 96;

// Loaded scenes with their built caster, shared by the tests (loading Conference takes a while).
struct Traced {
  Scene scene;
  std::unique_ptr<RayCaster> caster;
};

Traced& traced(const std::filesystem::path& file) {
  static std::map<std::string, std::unique_ptr<Traced>> cache;
  auto& slot = cache[file.string()];
  if (!slot) {
    slot = std::make_unique<Traced>();
    slot->scene = load_obj(file);
    slot->caster = make_reference_caster("embree-single");
    slot->caster->build(slot->scene);
  }
  return *slot;
}

double hit_fraction(Traced& t, const CameraPose& pose) {
  std::vector<Hit> hits(std::size_t(kW) * kH);
  FrameStats stats;
  t.caster->trace_primary(PinholeCamera(pose, kW, kH), hits, stats);
  std::size_t n = 0;
  for (const Hit& h : hits) n += h.hit() ? 1 : 0;
  return double(n) / double(hits.size());
}

struct Shipped {
  const char* config;
  std::vector<int> frames;  // checked frames
  double min_hit;
};

void check(const Shipped& s, const std::vector<std::string>& overrides = {}) {
  SCOPED_TRACE(s.config);
  const BenchConfig cfg = load_config(test::source_dir() / "configs" / s.config, overrides, test::shared_scenes_dir());
  OQ_REQUIRE_FILE(cfg.scene.resolved);
  const auto path = make_camera_path(cfg.camera);
  EXPECT_EQ(path->frames(), 50);
  EXPECT_EQ(cfg.render.width, 1024);
  EXPECT_EQ(cfg.render.height, 768);
  ASSERT_TRUE(cfg.scene.light.has_value());
  Traced& t = traced(cfg.scene.resolved);
  EXPECT_TRUE(t.scene.bounds().contains(*cfg.scene.light)) << "the light is outside the scene";
  for (int f : s.frames) EXPECT_GE(hit_fraction(t, path->at(f)), s.min_hit) << "frame " << f;
}

const std::vector<int> kWalkFrames = {0, 12, 25, 37, 49};
const std::vector<int> kEveryView = {0, 10, 20, 30, 40};

TEST(ShippedViews, Sibenik) {
  check({"sibenik.toml", {0}, 0.99});
  check({"sibenik-walk.toml", kWalkFrames, 0.99});
  check({"sibenik-aila-laine.toml", kEveryView, 0.98});
}

TEST(ShippedViews, SibenikAilaLaineNeedsItsTranslation) {
  const BenchConfig cfg = load_config(test::source_dir() / "configs" / "sibenik-aila-laine.toml",
                                      {"camera.translate=[0.0, 0.0, 0.0]"}, test::shared_scenes_dir());
  OQ_REQUIRE_FILE(cfg.scene.resolved);
  const auto path = make_camera_path(cfg.camera);
  Traced& t = traced(cfg.scene.resolved);
  for (int f : kEveryView) EXPECT_LT(hit_fraction(t, path->at(f)), 0.8) << "frame " << f;
}

TEST(ShippedViews, Conference) {
  check({"conference.toml", {0}, 0.999});
  check({"conference-walk.toml", kWalkFrames, 0.999});
  check({"conference-aila-laine.toml", kEveryView, 0.999});
}

TEST(ShippedViews, CornellBoxes) {
  check({"cornellbox-mirror.toml", {0}, 0.999});
  check({"cornellbox-sphere.toml", {0}, 0.999});
  check({"cornellbox-water.toml", {0}, 0.999});
}

}  // namespace
}  // namespace oqbench
