// The OQ method on Aila and Laine's AO and diffuse rays (renderer/core/sampled_rays.hpp): one ray
// set per sample index, each with its own query-pair hierarchy kept across frames, answered as
// truth answers the same rays; with and without the per-pixel rotation (which the OQ method's
// screen-patch grouping should feel), on the arcade hall, on a soup with degenerate triangles, and
// on Sibenik where ../shared is there.
#include "oq_test_support.hpp"
#include "renderer/core/sampled_rays.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace oqbench::oq {
namespace {

struct SampledCast {
  std::vector<std::uint64_t> queries;  // per frame, every set of the frame summed
  double worst_ao = 1.0, worst_diffuse = 1.0;
  std::size_t active = 0;  // active rays of a frame
};

// `frames` frames of `samples` AO sets (radius `radius`) and as many diffuse sets from truth's
// primary hits of `cam`, each cast by `oq` as its own RaySet and compared with truth's answers.
SampledCast cast_samples(OqMethod& oq, RayCaster& truth, const Scene& scene, const PinholeCamera& cam,
                         const SampleSpec& spec, int samples, float radius, int frames) {
  SampledCast out;
  const std::vector<Hit> hits = test::primary_hits(truth, cam);
  for (int f = 0; f < frames; ++f) {
    std::uint64_t queries = 0;
    out.active = 0;
    for (int s = 0; s < samples; ++s) {
      const RaySet ao_set{RayType::ao, 0, s}, diffuse_set{RayType::diffuse, 0, s};
      const RayImage ao = make_sampled_rays(scene, hits, cam.width(), cam.height(), cam.origin(), s, spec, radius);
      std::vector<std::uint8_t> got(ao.rays.size()), expected(ao.rays.size());
      FrameStats st, ts;
      oq.trace_occluded(ao_set, ao, got, st);
      truth.trace_occluded(ao_set, ao, expected, ts);
      out.worst_ao = std::min(out.worst_ao, test::compare_occlusion(ao, got, expected).fraction());
      queries += st.counters["queries"];

      const RayImage diffuse =
          make_sampled_rays(scene, hits, cam.width(), cam.height(), cam.origin(), s, spec, kInfinity);
      std::vector<Hit> h(diffuse.rays.size()), e(diffuse.rays.size());
      FrameStats sd, td;
      oq.trace_closest(diffuse_set, diffuse, h, sd);
      truth.trace_closest(diffuse_set, diffuse, e, td);
      out.worst_diffuse = std::min(out.worst_diffuse, test::active_hit_agreement(diffuse, h, e));
      queries += sd.counters["queries"];
      out.active += ao.active_count() + diffuse.active_count();
    }
    out.queries.push_back(queries);
  }
  return out;
}

// One frame of cast_samples by a new OQ method of `params` and truth, both built on `scene`.
SampledCast cast_on(const Scene& scene, const PinholeCamera& cam, const OqParams& params, const SampleSpec& spec,
                    int samples, float radius) {
  auto truth = test::truth_for(scene);
  OqMethod oq(params);
  oq.build(scene);
  return cast_samples(oq, *truth, scene, cam, spec, samples, radius, 1);
}

TEST(OqSampledRays, EverySampleIsItsOwnSetKeptAcrossFramesAndAgreesWithTruth) {
  const Scene hall = make_arcade_hall();
  const PinholeCamera cam(hall_camera_pose(), 64, 48);
  auto truth = test::truth_for(hall);
  OqMethod oq(test::test_params());
  oq.build(hall);
  const float radius = 0.25f * hall.bounds().diagonal();
  const SampledCast c = cast_samples(oq, *truth, hall, cam, SampleSpec{}, 4, radius, 2);
  // Measured 1.000000 for both: the same rays, the same answers.
  EXPECT_GE(c.worst_ao, 0.9999);
  EXPECT_GE(c.worst_diffuse, 0.9999);
  EXPECT_GT(c.active, 8u * 64u * 40u);
  // One set per (type, sample), each cast once a frame.
  std::map<std::string, int> frames;
  for (const RaySetInfo& i : oq.ray_sets()) frames[ray_set_name(i.key)] = i.frames;
  const std::map<std::string, int> expected = {{"ao:0", 2},      {"ao:1", 2},      {"ao:2", 2},      {"ao:3", 2},
                                               {"diffuse:0", 2}, {"diffuse:1", 2}, {"diffuse:2", 2}, {"diffuse:3", 2}};
  EXPECT_EQ(frames, expected);
  // The second frame of the same view starts from each set's kept hierarchy: fewer queries
  // (measured 15,363 -> 4,832, 0.31).
  ASSERT_EQ(c.queries.size(), 2u);
  EXPECT_LT(double(c.queries[1]), 0.4 * double(c.queries[0])) << c.queries[0] << " -> " << c.queries[1];
}

TEST(OqSampledRays, WithoutTheRotationAPatchsRaysAreParallelAndNeedFewerQueries) {
  const Scene hall = make_arcade_hall();
  const PinholeCamera cam(hall_camera_pose(), 64, 48);
  const float radius = 0.25f * hall.bounds().diagonal();
  const SampledCast r = cast_on(hall, cam, test::test_params(), SampleSpec{1, true}, 4, radius);
  const SampledCast f = cast_on(hall, cam, test::test_params(), SampleSpec{1, false}, 4, radius);
  EXPECT_GE(f.worst_ao, 0.9999);
  EXPECT_GE(f.worst_diffuse, 0.9999);
  // Measured 8,724 against the rotated rays' 15,363 (0.57): the same agreement for fewer queries.
  EXPECT_LT(double(f.queries[0]), 0.65 * double(r.queries[0])) << f.queries[0] << " vs " << r.queries[0];
}

TEST(OqSampledRays, DegenerateTrianglesAndGrazingHitsCastNothingWrong) {
  const Scene soup = make_random_soup(3000, 5, 0.2f);  // a fifth of the triangles degenerate
  const SampledCast c =
      cast_on(soup, PinholeCamera(soup_camera_pose(), 64, 48), test::small_params(), SampleSpec{3, true}, 3, 0.3f);
  // Measured 1.000000 for both (7,308 active rays: misses and degenerate hits cast none).
  EXPECT_GE(c.worst_ao, 0.9999);
  EXPECT_GE(c.worst_diffuse, 0.9999);
  EXPECT_GT(c.active, 0u);
}

TEST(OqSampledRays, SibenikAgreesWithTruth) {
  OQ_REQUIRE_FILE(test::shared_scenes_dir() / "sibenik" / "sibenik.obj");
  // The framework's radius for Sibenik: 5 units.
  const SampledCast c =
      cast_on(test::sibenik(), test::sibenik_nave_camera(96, 72), test::test_params(), SampleSpec{}, 2, 5.f);
  // Measured 1.000000 for both (27,624 active rays).
  EXPECT_GE(c.worst_ao, 0.9999);
  EXPECT_GE(c.worst_diffuse, 0.9999);
}

}  // namespace
}  // namespace oqbench::oq
