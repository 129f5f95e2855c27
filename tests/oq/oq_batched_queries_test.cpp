// The batched pair tests (OqParams::batched_queries): one instanced draw per batch that counts
// each pair's passing samples into an SSBO must give exactly what one occlusion query per pair
// gives (the same sample counts, so the same decisions): every hit and every counter, bit for bit,
// with the early-out and the waves on and off, with a visibility threshold (which reads the counts
// themselves) and with a query stride. Only the draw calls differ (query_draws): one per query
// without batching, one per batch of query_batch with it.
#include "oq_test_support.hpp"
#include "three_frame_casts.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

using test::Cast;
using test::Kind;

void expect_same_as_occlusion_queries(const Scene& scene, const PinholeCamera& cam, const PinholeCamera& moved,
                                      OqParams p) {
  for (Kind kind : {Kind::Primary, Kind::Shadow, Kind::Reflection}) {
    SCOPED_TRACE(testing::Message() << "kind " << int(kind));
    p.batched_queries = false;
    const Cast queries = test::cast(scene, cam, moved, kind, p);
    p.batched_queries = true;
    const Cast batched = test::cast(scene, cam, moved, kind, p);
    for (std::size_t f = 0; f < 3; ++f) {
      EXPECT_EQ(test::differing_answers(batched, queries, f), 0u) << "frame " << f;
      auto one_each = queries.stats[f].counters, in_batches = batched.stats[f].counters;
      const std::uint64_t n = one_each.at("queries");
      EXPECT_EQ(one_each.at("query_draws"), n) << "frame " << f;
      EXPECT_LE(in_batches.at("query_draws"), n) << "frame " << f;
      EXPECT_GE(in_batches.at("query_draws") * std::uint64_t(p.pairing.query_batch), n) << "frame " << f;
      one_each.erase("query_draws");
      in_batches.erase("query_draws");
      EXPECT_EQ(in_batches, one_each) << "frame " << f;
    }
    EXPECT_GT(batched.stats[0].counters.at("queries"), 0u);
  }
}

TEST(OqBatchedQueries, SameAsOneOcclusionQueryPerPair) {
  const Scene scene = make_grid_scene(10);
  const PinholeCamera cam = test::grid_camera(64, 48),
                      moved = test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48);
  for (int rounds : {0, 64})
    for (int wave : {0, 64}) {
      SCOPED_TRACE(testing::Message() << "early_out_rounds " << rounds << " query_wave " << wave);
      OqParams p = test::small_params();
      p.early_out_rounds = rounds;
      p.pairing.query_wave = wave;
      expect_same_as_occlusion_queries(scene, cam, moved, p);
    }
}

TEST(OqBatchedQueries, SameWithAVisibilityThresholdAStrideAndADeepScene) {
  OqParams p = test::small_params();
  p.pairing.visibility_threshold = 3;  // decisions read the sample counts themselves
  p.query_stride = 2;
  expect_same_as_occlusion_queries(make_grid_scene(10), test::grid_camera(64, 48),
                                   test::look_at({-0.4f, 0.9f, 2.0f}, {0.f, 0.f, 0.f}, 64, 48), p);
  expect_same_as_occlusion_queries(make_random_soup(1500, 11, 0.2f),
                                   test::look_at({0.5f, 0.5f, 2.4f}, {0.5f, 0.5f, 0.f}, 48, 36),
                                   test::look_at({0.9f, 0.4f, 2.2f}, {0.5f, 0.5f, 0.f}, 48, 36), test::small_params());
}

}  // namespace
}  // namespace oqbench::oq
