// The factory of reference methods and the interface contract every caster keeps (sizes,
// inactive rays, trace before build).
#include "reference/reference_casters.hpp"
#include "reference_test_support.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <stdexcept>

namespace oqbench {
namespace {

TEST(ReferenceCasters, NamesAndFactory) {
  const std::vector<std::string> expected = {"embree-single", "embree-packet4", "embree-packet8", "embree-packet16",
                                             "truth"};
  EXPECT_EQ(reference_caster_names(), expected);
  for (const std::string& name : expected) EXPECT_EQ(make_reference_caster(name)->name(), name);
}

TEST(ReferenceCasters, UnknownNameListsTheKnownOnes) {
  try {
    make_reference_caster("embree-packet32");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'embree-packet32'"), std::string::npos) << msg;
    for (const auto& n : reference_caster_names()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST(ReferenceCasters, OptionsReachTheCasters) {
  const Scene scene = make_random_soup(200, 2);
  ReferenceOptions options;
  options.embree_robust = false;
  options.truth_bvh.max_leaf_triangles = 1;
  EXPECT_EQ(test::built("embree-packet8", scene, options)->build_info().at("embree_robust"), 0.0);
  EXPECT_EQ(test::built("embree-packet8", scene)->build_info().at("embree_robust"), 1.0);
  const auto truth = test::built("truth", scene, options)->build_info();
  EXPECT_EQ(truth.at("bvh_max_leaf_triangles"), 1.0);
  EXPECT_EQ(truth.at("bvh_leaves"), 200.0);
}

TEST(ReferenceCasters, EmbreeVersionIsThree) {
  EXPECT_TRUE(std::regex_match(embree_version(), std::regex(R"(3\.\d+\.\d+)"))) << embree_version();
}

TEST(ReferenceCasters, BuildInfo) {
  const Scene scene = make_random_soup(300, 1, 0.1f);
  for (const std::string& name : reference_caster_names()) {
    const auto c = test::built(name, scene);
    const auto info = c->build_info();
    if (name == "truth") {
      EXPECT_GT(info.at("bvh_nodes"), 1.0);
      EXPECT_GT(info.at("bvh_sah_cost"), 0.0);
      EXPECT_GE(info.at("truth_build_ms"), 0.0);
    } else {
      EXPECT_EQ(info.at("embree_triangles"), 300.0);
      EXPECT_EQ(info.at("embree_degenerate_triangles"), 30.0);
      EXPECT_GE(info.at("embree_build_ms"), 0.0);
    }
  }
}

TEST(ReferenceCasters, RejectMisuse) {
  const Scene scene = make_grid_scene(2);
  const PinholeCamera cam(CameraPose{}, 8, 4);
  for (const std::string& name : reference_caster_names()) {
    SCOPED_TRACE(name);
    auto c = make_reference_caster(name);
    std::vector<Hit> hits(32);
    FrameStats stats;
    EXPECT_THROW(c->trace_primary(cam, hits, stats), std::logic_error);  // before build
    c->build(scene);
    std::vector<Hit> wrong(31);
    EXPECT_THROW(c->trace_primary(cam, wrong, stats), std::invalid_argument);
    RayImage rays(8, 4);
    std::vector<std::uint8_t> occ(5);
    EXPECT_THROW(c->trace_occluded(RaySet{RayType::shadow, 0}, rays, occ, stats), std::invalid_argument);
    EXPECT_THROW(c->trace_closest(RaySet{RayType::reflection, 0}, rays, wrong, stats), std::invalid_argument);
  }
}

TEST(ReferenceCasters, EmptySceneAndInactiveRays) {
  const Scene empty;
  const PinholeCamera cam(CameraPose{}, 5, 3);
  RayImage rays(5, 3);  // all inactive
  rays.rays[4] = Ray{glm::vec3(0.f), 0.f, glm::vec3(0.f, 0.f, -1.f), kInfinity};
  for (const std::string& name : reference_caster_names()) {
    SCOPED_TRACE(name);
    const auto c = test::built(name, empty);
    for (const Hit& h : test::trace_primary(*c, cam)) EXPECT_FALSE(h.hit());
    for (const Hit& h : test::trace_closest(*c, rays)) EXPECT_FALSE(h.hit());
    for (std::uint8_t o : test::trace_occluded(*c, rays)) EXPECT_EQ(o, 0);
  }
  // Inactive rays of a real scene are skipped too, even when they point at geometry.
  const Scene grid = make_grid_scene(4);
  RayImage down(3, 2);
  for (Ray& r : down.rays) r = Ray{glm::vec3(0.f, 1.f, 0.f), 0.f, glm::vec3(0.f, -1.f, 0.f), -1.f};
  down.rays[1].tfar = kInfinity;
  for (const std::string& name : reference_caster_names()) {
    SCOPED_TRACE(name);
    const auto c = test::built(name, grid);
    const auto hits = test::trace_closest(*c, down);
    const auto occ = test::trace_occluded(*c, down);
    for (std::size_t i = 0; i < hits.size(); ++i) {
      EXPECT_EQ(hits[i].hit(), i == 1);
      EXPECT_EQ(occ[i], i == 1 ? 1 : 0);
    }
  }
}

}  // namespace
}  // namespace oqbench
