// The early-out lever (OqParams::early_out_rounds): front-to-back rounds whose fragments stop where
// the depth test would reject all they could find. It must change no hit, no occlusion answer and
// no query result, bit for bit, on every kind of ray and at the extremes, and only lower the
// counted ray-box and ray-triangle tests.
#include "oq_test_support.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "secondary_ray_builders.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

struct Cast {
  std::vector<std::vector<Hit>> hits;               // per frame (closest-hit casts)
  std::vector<std::vector<std::uint8_t>> occluded;  // per frame (any-hit casts)
  std::vector<FrameStats> stats;
};

enum class Kind { Primary, Shadow, Reflection };

// Three frames of `kind` with early_out_rounds = `rounds`, the camera moving after frame 1.
Cast cast(const Scene& scene, const PinholeCamera& cam, const PinholeCamera& moved, Kind kind, int rounds) {
  OqParams p = test::small_params();
  p.early_out_rounds = rounds;
  OqMethod oq(p);
  oq.build(scene);
  auto truth = test::truth_for(scene);
  Cast c;
  for (int f = 0; f < 3; ++f) {
    const PinholeCamera& view = f < 2 ? cam : moved;
    const std::size_t n = std::size_t(view.width()) * std::size_t(view.height());
    FrameStats s;
    if (kind == Kind::Primary) {
      std::vector<Hit> h(n);
      oq.trace_primary(view, h, s);
      c.hits.push_back(std::move(h));
    } else {
      const RayImage eye = test::camera_rays(view);
      const std::vector<Hit> first = test::closest(*truth, eye);
      if (kind == Kind::Shadow) {
        const RayImage rays = test::shadow_rays_at(scene, eye, first, glm::vec3(0.4f, 1.1f, 0.3f));
        std::vector<std::uint8_t> o(n);
        oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, o, s);
        c.occluded.push_back(std::move(o));
      } else {
        const RayImage rays = test::reflected(scene, eye, first);
        std::vector<Hit> h(n);
        oq.trace_closest(RaySet{RayType::reflection, 0}, rays, h, s);
        c.hits.push_back(std::move(h));
      }
    }
    c.stats.push_back(s);
  }
  return c;
}

void expect_same_answers_less_work(const Scene& scene, const PinholeCamera& cam, const PinholeCamera& moved,
                                   bool expect_savings = true) {
  for (Kind kind : {Kind::Primary, Kind::Shadow, Kind::Reflection}) {
    SCOPED_TRACE(testing::Message() << "kind " << int(kind));
    const Cast off = cast(scene, cam, moved, kind, 0);
    std::uint64_t saved = 0;
    for (int rounds : {1, 3, 64}) {
      SCOPED_TRACE(testing::Message() << "rounds " << rounds);
      const Cast on = cast(scene, cam, moved, kind, rounds);
      for (std::size_t f = 0; f < 3; ++f) {
        if (kind == Kind::Shadow) {
          EXPECT_EQ(on.occluded[f], off.occluded[f]) << "frame " << f;
        } else {
          ASSERT_EQ(on.hits[f].size(), off.hits[f].size());
          std::size_t differ = 0;
          for (std::size_t i = 0; i < on.hits[f].size(); ++i) {
            const Hit& a = on.hits[f][i];
            const Hit& b = off.hits[f][i];
            differ += !(a.prim == b.prim && std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
                        a.u == b.u && a.v == b.v);
          }
          EXPECT_EQ(differ, 0u) << "frame " << f;
        }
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

PinholeCamera view(glm::vec3 position, glm::vec3 target, int w, int h, float fov = 55.f) {
  CameraPose pose;
  pose.position = position;
  pose.forward = target - position;
  pose.fov_y_deg = fov;
  return PinholeCamera(pose, w, h);
}

TEST(OqEarlyOut, SameAnswersLessWorkOnAGrid) {
  const Scene scene = make_grid_scene(10);
  expect_same_answers_less_work(scene, test::grid_camera(64, 48), view({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48));
}

TEST(OqEarlyOut, SameAnswersWithAxisParallelRaysInABoxRoom) {
  // Odd sizes: exact zero direction components on the centre row and column; rays along the
  // walls' planes.
  const Scene scene = make_box_room(4.f);
  expect_same_answers_less_work(scene, view({0.f, 0.f, 0.f}, {0.f, 0.f, -1.f}, 63, 47, 90.f),
                                view({0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, 63, 47, 90.f), false);
}

TEST(OqEarlyOut, SameAnswersWithDegenerateTrianglesAndAtTinyAndHugeScales) {
  expect_same_answers_less_work(make_random_soup(1500, 11, 0.2f), view({0.5f, 0.5f, 2.4f}, {0.5f, 0.5f, 0.f}, 48, 36),
                                view({0.9f, 0.4f, 2.2f}, {0.5f, 0.5f, 0.f}, 48, 36), false);
  for (float scale : {1e-4f, 1e4f}) {
    SCOPED_TRACE(testing::Message() << "scale " << scale);
    const test::ScaledGrid g = test::scaled_grid(scale);
    CameraPose moved = g.pose;
    const glm::vec3 offset = glm::vec3(3.f, -2.f, 5.f) * scale;
    moved.position = glm::vec3(-0.5f, 1.0f, 2.0f) * scale + offset;
    moved.forward = offset - moved.position;
    expect_same_answers_less_work(g.scene, PinholeCamera(g.pose, 48, 36), PinholeCamera(moved, 48, 36));
  }
}

}  // namespace
}  // namespace oqbench::oq
