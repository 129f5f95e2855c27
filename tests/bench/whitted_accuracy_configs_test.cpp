// The Whitted accuracy tests (tests/whitted/whitted_accuracy.hpp) on the views of the shipped Cornell
// box configs, read as oqbench reads them (bench's config, [camera] and [scene] readers).
#include "bench/camera_build.hpp"
#include "bench/config.hpp"
#include "bench/scene_source.hpp"
#include "test_support.hpp"
#include "whitted/whitted_accuracy.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace oqbench {
namespace {

using test::Case;
using test::expect_all_agree;

Case from_config(const std::string& name, int width, int height) {
  const BenchConfig c = load_config(test::source_dir() / "configs" / name,
                                    {fmt::format("render.width={}", width), fmt::format("render.height={}", height)});
  Case k;
  k.scene = load_scene(c.scene);
  k.light = scene_light(c.scene, k.scene);
  k.pose = make_camera_path(c.camera, default_pose(c.scene, k.scene))->at(0);
  return k;
}

std::filesystem::path cornell(const std::string& file) { return test::shared_scenes_dir() / "cornell_box" / file; }

TEST(WhittedAccuracy, CornellBoxSphere) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Sphere.obj"));
  expect_all_agree(from_config("cornellbox-sphere.toml", 160, 120), 160, 120, 125.0);  // measured 132.0
}

TEST(WhittedAccuracy, CornellBoxWater) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Water.obj"));
  expect_all_agree(from_config("cornellbox-water.toml", 160, 120), 160, 120, 125.0);  // measured 130.7
}

TEST(WhittedAccuracy, CornellBoxMirror) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Mirror.obj"));
  // The config's camera (x = 0, y = 1) sees the floor / right-wall edge (x = 1, y = 0) along the
  // image diagonal: with an even width and height, the diagonal pixels' rays meet that edge exactly,
  // a tie between a white and a green triangle that the tracers break differently. An odd width
  // moves the pixel centres off it.
  // Measured 55.4 dB: a few ties on other edges remain.
  expect_all_agree(from_config("cornellbox-mirror.toml", 161, 120), 161, 120, 52.0);
}

TEST(WhittedAccuracy, OqMethodCornellBoxSphere) {
  OQ_REQUIRE_FILE(cornell("CornellBox-Sphere.obj"));
  expect_all_agree(from_config("cornellbox-sphere.toml", 160, 120), 160, 120, 125.0, {"oq"}, 2);  // measured 133.2
}

}  // namespace
}  // namespace oqbench
