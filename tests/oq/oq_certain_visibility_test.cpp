// The certain-visibility lever (OqParams::certain_visibility): step 3 takes a pair of camera rays
// as visible without a query where one of its rays surely meets the box in a pixel nothing was
// rendered in yet. Such a query would have passed, so without waves (every query meets step 2's
// depth) the pairing makes exactly the same decisions: the same hierarchy, renders and hits, with
// the skipped queries counted in queries_certain. With waves (the default) the order of the
// results moves, so only the answers are compared there, and the first frame must save queries.
#include "oq_test_support.hpp"
#include "three_frame_casts.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::Cast;
using test::Kind;

struct Views {
  Scene scene;
  PinholeCamera cam, moved;
};

std::vector<Views> views() {
  std::vector<Views> v;
  v.push_back(
      {make_grid_scene(10), test::grid_camera(64, 48), test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48)});
  v.push_back({make_random_soup(1500, 11, 0.2f), test::look_at({0.5f, 0.5f, 2.4f}, {0.5f, 0.5f, 0.f}, 48, 36),
               test::look_at({0.9f, 0.4f, 2.2f}, {0.5f, 0.5f, 0.f}, 48, 36)});
  const test::ScaledGrid tiny = test::scaled_grid(1e-4f), huge = test::scaled_grid(1e4f);
  v.push_back({tiny.scene, PinholeCamera(tiny.pose, 48, 36), PinholeCamera(tiny.pose, 48, 36)});
  v.push_back({huge.scene, PinholeCamera(huge.pose, 48, 36), PinholeCamera(huge.pose, 48, 36)});
  return v;
}

TEST(OqCertainVisibility, WithoutWavesTheSameDecisionsWithFewerQueries) {
  for (const Views& v : views()) {
    SCOPED_TRACE(testing::Message() << v.scene.triangle_count() << " triangles");
    for (int stride : {1, 2}) {
      OqParams p = test::small_params();
      p.pairing.query_wave = 0;
      p.query_stride = stride;
      p.certain_visibility = false;
      const Cast off = test::cast(v.scene, v.cam, v.moved, Kind::Primary, p);
      p.certain_visibility = true;
      const Cast on = test::cast(v.scene, v.cam, v.moved, Kind::Primary, p);
      for (std::size_t f = 0; f < 3; ++f) {
        auto k = [&](const Cast& c, const char* name) { return c.stats[f].counters.at(name); };
        EXPECT_EQ(test::differing_answers(on, off, f), 0u) << "frame " << f;
        // (tri_tests may move a little: the renders of step 4 come in another order, and the
        // early-out's rounds skip other fragments.)
        for (const char* name : {"qph_pairs", "qph_leaves", "pairs_rendered", "splits", "merges"})
          EXPECT_EQ(k(on, name), k(off, name)) << name << " frame " << f;
        EXPECT_EQ(k(on, "queries") + k(on, "queries_certain"), k(off, "queries")) << "frame " << f;
        EXPECT_EQ(k(on, "queries_visible") + k(on, "queries_certain"), k(off, "queries_visible")) << "frame " << f;
        EXPECT_LE(k(on, "box_tests"), k(off, "box_tests")) << "frame " << f;
        EXPECT_EQ(k(off, "queries_certain"), 0u);
      }
      EXPECT_GT(on.stats[0].counters.at("queries_certain"), 0u);
    }
  }
}

TEST(OqCertainVisibility, WithWavesTheSameAnswersAndAFirstFrameWithFewerQueries) {
  for (const Views& v : views()) {
    SCOPED_TRACE(testing::Message() << v.scene.triangle_count() << " triangles");
    OqParams p = test::small_params();
    p.certain_visibility = false;
    const Cast off = test::cast(v.scene, v.cam, v.moved, Kind::Primary, p);
    p.certain_visibility = true;
    const Cast on = test::cast(v.scene, v.cam, v.moved, Kind::Primary, p);
    for (std::size_t f = 0; f < 3; ++f) EXPECT_EQ(test::differing_answers(on, off, f), 0u) << "frame " << f;
    EXPECT_LT(on.stats[0].counters.at("queries"), off.stats[0].counters.at("queries"));
  }
}

TEST(OqCertainVisibility, OnlyForCameraRaysAndExactVisibility) {
  const Views v = views().front();
  OqParams p = test::small_params();
  p.certain_visibility = true;
  for (Kind kind : {Kind::Shadow, Kind::Reflection})
    EXPECT_EQ(test::cast(v.scene, v.cam, v.moved, kind, p).stats[0].counters.at("queries_certain"), 0u);
  p.pairing.visibility_threshold = 2;  // an approximate threshold needs the counts: every pair is queried
  EXPECT_EQ(test::cast(v.scene, v.cam, v.moved, Kind::Primary, p).stats[0].counters.at("queries_certain"), 0u);
}

}  // namespace
}  // namespace oqbench::oq
