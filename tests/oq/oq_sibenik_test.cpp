// The OQ method on a real scene at a small resolution: Sibenik (skipped when ../shared is absent).
#include "oq_test_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

TEST(OqSibenik, PrimaryAndShadowRaysAgreeWithTruth) {
  OQ_REQUIRE_FILE(test::shared_scenes_dir() / "sibenik" / "sibenik.obj");
  const Scene& scene = test::sibenik();
  const int w = 128, h = 96;
  const PinholeCamera cam = test::sibenik_nave_camera(w, h);
  auto truth = test::truth_for(scene);
  std::vector<Hit> expected(std::size_t(w) * h), got(expected.size());
  FrameStats ts;
  truth->trace_primary(cam, expected, ts);
  const glm::vec3 light(0.f, -5.f, 0.f);
  const RayImage rays = make_shadow_rays(scene, expected, w, h, cam.origin(), light);
  std::vector<std::uint8_t> occ_expected(rays.rays.size()), occ_got(rays.rays.size());
  truth->trace_occluded(RaySet{RayType::shadow, 0}, rays, occ_expected, ts);
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph})
    for (bool coherence : {true, false}) {
      SCOPED_TRACE(testing::Message() << split_criterion_name(split) << " coherence " << coherence);
      OqParams p = test::test_params();
      p.max_leaf_triangles = 16;
      p.sph_depth = 4;
      p.pairing.split = split;
      p.temporal_coherence = coherence;
      OqMethod oq(p);
      oq.build(scene);
      std::vector<std::uint64_t> queries;
      for (int f = 0; f < 2; ++f) {
        FrameStats s;
        oq.trace_primary(cam, got, s);
        // Decisions: the queries and the pairs taken as visible without one (certain_visibility).
        queries.push_back(s.counters["queries"] + s.counters["queries_certain"]);
        const auto g = test::compare_hits(got, expected);
        // Sibenik has 217 duplicate and many coplanar overlapping triangles: where two are hit at
        // the same distance either is right (truth picks by its traversal order).
        EXPECT_GE(g.fraction_with_ties(), 0.9998) << g.agree << " + " << g.ties << " ties of " << g.rays;
        EXPECT_GE(g.fraction(), 0.994) << g.agree << " of " << g.rays;  // measured 0.99528 (ties)
        EXPECT_LE(g.t_off, g.rays / 1000);
        EXPECT_LE(g.t_rel_max, 1e-6) << "relative hit-distance error";  // measured 8.03e-7 in every case
        FrameStats ss;
        oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, occ_got, ss);
        const auto o = test::compare_occlusion(rays, occ_got, occ_expected);
        EXPECT_GE(o.fraction(), 0.9998) << o.agree << " of " << o.rays;  // measured 1.0
      }
      if (coherence) {
        EXPECT_LT(2 * queries[1], queries[0]);
      }
    }
}

}  // namespace
}  // namespace oqbench::oq
