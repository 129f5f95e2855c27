// The footprint lever (OqParams::clip_footprint): camera rays draw each pair over its patch clipped
// to the pixels its box can cover. It must change no hit, no occlusion answer, no query result and
// no pair counter, bit for bit, at the extremes too, and only lower the counted ray-box tests
// (the fragments no longer drawn are rays that miss the box, which skip the triangles anyway).
#include "oq_test_support.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "three_frame_casts.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::Cast;
using test::Kind;

OqParams with_clip(bool clip, bool gpu_counters = true) {
  OqParams p = test::small_params();
  p.clip_footprint = clip;
  p.gpu_counters = gpu_counters;
  return p;
}

// Returns the box tests the lever saved over the three frames of both kinds.
std::uint64_t expect_same_answers_fewer_box_tests(const Scene& scene, const PinholeCamera& cam,
                                                  const PinholeCamera& moved) {
  std::uint64_t saved = 0;
  for (Kind kind : {Kind::Primary, Kind::Shadow}) {  // shadow rays: texture rays, never clipped
    SCOPED_TRACE(testing::Message() << "kind " << int(kind));
    const Cast off = test::cast(scene, cam, moved, kind, with_clip(false));
    const Cast on = test::cast(scene, cam, moved, kind, with_clip(true));
    for (std::size_t f = 0; f < 3; ++f) {
      EXPECT_EQ(test::differing_answers(on, off, f), 0u) << "frame " << f;
      auto counters = [&](const Cast& c) { return c.stats[f].counters; };
      for (const char* k :
           {"queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "tri_tests", "queries_certain"})
        EXPECT_EQ(counters(on).at(k), counters(off).at(k)) << k << " frame " << f;
      EXPECT_LE(counters(on).at("box_tests"), counters(off).at("box_tests")) << "frame " << f;
      if (kind == Kind::Shadow) {
        EXPECT_EQ(counters(on).at("box_tests"), counters(off).at("box_tests"));
      }
      saved += counters(off).at("box_tests") - counters(on).at("box_tests");
    }
  }
  return saved;
}

TEST(OqFootprint, SameAnswersFewerBoxTestsOnAGrid) {
  const Scene scene = make_grid_scene(10);
  EXPECT_GT(expect_same_answers_fewer_box_tests(scene, test::grid_camera(64, 48),
                                                test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48)),
            0u);
}

// Looking straight down on the grid: a leaf's box projects to the rectangle of its corners'
// bounds, its triangles filling it to the edges, so a footprint a pixel too tight on any side
// loses hits (a mutation that clips one pixel more on one side fails here).
TEST(OqFootprint, SameAnswersWhereBoxesProjectToTheirBounds) {
  const Scene scene = make_grid_scene(12);
  CameraPose down;
  down.position = {0.013f, 1.7f, 0.021f};
  down.forward = {0.f, -1.f, 0.f};
  down.up = {0.f, 0.f, -1.f};
  down.fov_y_deg = 50.f;
  CameraPose moved = down;
  moved.position = {-0.09f, 1.5f, 0.07f};
  EXPECT_GT(expect_same_answers_fewer_box_tests(scene, PinholeCamera(down, 80, 60), PinholeCamera(moved, 80, 60)), 0u);
}

// The CPU's estimate of the box tests (gpu_counters = false) counts the clipped rectangles the GPU
// draws: it equals the shaders' count, as without the lever.
TEST(OqFootprint, TheCpuCountsTheClippedFootprints) {
  const Scene scene = make_grid_scene(10);
  const PinholeCamera cam = test::grid_camera(64, 48),
                      moved = test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48);
  OqParams cpu = with_clip(true, false);
  cpu.early_out_rounds = 0;  // the early-out's skips are the shaders' alone
  OqParams gpu = cpu;
  gpu.gpu_counters = true;
  const Cast a = test::cast(scene, cam, moved, Kind::Primary, cpu),
             b = test::cast(scene, cam, moved, Kind::Primary, gpu);
  for (std::size_t f = 0; f < 3; ++f)
    EXPECT_EQ(a.stats[f].counters.at("box_tests"), b.stats[f].counters.at("box_tests"));
}

TEST(OqFootprint, SameAnswersWithAxisParallelRaysInABoxRoom) {
  // The eye inside the room: boxes around it have corners behind the eye and keep their patch.
  const Scene scene = make_box_room(4.f);
  expect_same_answers_fewer_box_tests(scene, test::look_at({0.f, 0.f, 0.f}, {0.f, 0.f, -1.f}, 63, 47, 90.f),
                                      test::look_at({0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, 63, 47, 90.f));
}

TEST(OqFootprint, SameAnswersWithDegenerateTrianglesAndAtTinyAndHugeScales) {
  EXPECT_GT(expect_same_answers_fewer_box_tests(make_random_soup(1500, 11, 0.2f),
                                                test::look_at({0.5f, 0.5f, 2.4f}, {0.5f, 0.5f, 0.f}, 48, 36),
                                                test::look_at({0.9f, 0.4f, 2.2f}, {0.5f, 0.5f, 0.f}, 48, 36)),
            0u);
  for (float scale : {1e-4f, 1e4f}) {
    SCOPED_TRACE(testing::Message() << "scale " << scale);
    const test::ScaledGrid g = test::scaled_grid(scale);
    const CameraPose moved = test::scaled_grid_moved_pose(g, scale);
    EXPECT_GT(expect_same_answers_fewer_box_tests(g.scene, PinholeCamera(g.pose, 48, 36), PinholeCamera(moved, 48, 36)),
              0u);
  }
}

TEST(OqFootprint, SameAnswersOnSibenik) {
  OQ_REQUIRE_FILE(test::shared_scenes_dir() / "sibenik" / "sibenik.obj");
  const Scene& scene = test::sibenik();
  CameraPose moved;
  moved.position = {-16.f, -10.5f, 1.f};
  moved.forward = {1.f, 0.05f, -0.1f};
  moved.fov_y_deg = 60.f;
  EXPECT_GT(expect_same_answers_fewer_box_tests(scene, test::sibenik_nave_camera(96, 72), PinholeCamera(moved, 96, 72)),
            0u);
}

}  // namespace
}  // namespace oqbench::oq
