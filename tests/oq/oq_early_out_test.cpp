// The early-out lever (OqParams::early_out_rounds): front-to-back rounds whose fragments stop where
// the depth test would reject all they could find. It must change no hit, no occlusion answer and
// no query result, bit for bit, on every kind of ray and at the extremes, and only lower the
// counted ray-box and ray-triangle tests.
#include "oq_test_support.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "secondary_ray_builders.hpp"
#include "three_frame_casts.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::Cast;
using test::Kind;

OqParams with_rounds(int rounds) {
  OqParams p = test::small_params();
  p.early_out_rounds = rounds;
  return p;
}

void expect_same_answers_less_work(const Scene& scene, const PinholeCamera& cam, const PinholeCamera& moved,
                                   bool expect_savings = true) {
  for (Kind kind : {Kind::Primary, Kind::Shadow, Kind::Reflection}) {
    SCOPED_TRACE(testing::Message() << "kind " << int(kind));
    const Cast off = test::cast(scene, cam, moved, kind, with_rounds(0));
    std::uint64_t saved = 0;
    for (int rounds : {1, 3, 64}) {
      SCOPED_TRACE(testing::Message() << "rounds " << rounds);
      const Cast on = test::cast(scene, cam, moved, kind, with_rounds(rounds));
      for (std::size_t f = 0; f < 3; ++f) {
        EXPECT_EQ(test::differing_answers(on, off, f), 0u) << "frame " << f;
        auto counters = [&](const Cast& c) { return c.stats[f].counters; };
        for (const char* k : {"queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered"})
          EXPECT_EQ(counters(on).at(k), counters(off).at(k)) << k << " frame " << f;
        EXPECT_LE(counters(on).at("box_tests"), counters(off).at("box_tests")) << "frame " << f;
        EXPECT_LE(counters(on).at("tri_tests"), counters(off).at("tri_tests")) << "frame " << f;
        saved += counters(off).at("box_tests") + counters(off).at("tri_tests") - counters(on).at("box_tests") -
                 counters(on).at("tri_tests");
      }
    }
    // Reflection rays have no near bound, and with few visible pairs a single round: nothing to
    // save is possible there.
    if (expect_savings && kind != Kind::Reflection) {
      EXPECT_GT(saved, 0u);
    }
  }
}

TEST(OqEarlyOut, SameAnswersLessWorkOnAGrid) {
  const Scene scene = make_grid_scene(10);
  expect_same_answers_less_work(scene, test::grid_camera(64, 48),
                                test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48));
}

TEST(OqEarlyOut, SameAnswersWithAxisParallelRaysInABoxRoom) {
  // Odd sizes: exact zero direction components on the centre row and column; rays along the
  // walls' planes.
  const Scene scene = make_box_room(4.f);
  expect_same_answers_less_work(scene, test::look_at({0.f, 0.f, 0.f}, {0.f, 0.f, -1.f}, 63, 47, 90.f),
                                test::look_at({0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, 63, 47, 90.f), false);
}

TEST(OqEarlyOut, SameAnswersWithDegenerateTrianglesAndAtTinyAndHugeScales) {
  expect_same_answers_less_work(make_random_soup(1500, 11, 0.2f),
                                test::look_at({0.5f, 0.5f, 2.4f}, {0.5f, 0.5f, 0.f}, 48, 36),
                                test::look_at({0.9f, 0.4f, 2.2f}, {0.5f, 0.5f, 0.f}, 48, 36), false);
  for (float scale : {1e-4f, 1e4f}) {
    SCOPED_TRACE(testing::Message() << "scale " << scale);
    const test::ScaledGrid g = test::scaled_grid(scale);
    const CameraPose moved = test::scaled_grid_moved_pose(g, scale);
    expect_same_answers_less_work(g.scene, PinholeCamera(g.pose, 48, 36), PinholeCamera(moved, 48, 36));
  }
}

}  // namespace
}  // namespace oqbench::oq
