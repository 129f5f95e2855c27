// The ground truth against Embree on a real scene: Sibenik at 256x192 from inside the nave.
#include "reference_test_support.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/obj_loader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(SibenikAgreement, TruthMatchesEmbreeOnPrimaryAndShadowRays) {
  const auto path = test::shared_scenes_dir() / "sibenik" / "sibenik.obj";
  OQ_REQUIRE_FILE(path);
  const Scene scene = load_obj(path);
  // In the nave (the model is +Y up, its long axis x), looking down it towards the apse.
  CameraPose pose;
  pose.position = {-15.f, -9.f, 0.f};
  pose.forward = {1.f, 0.05f, 0.f};
  pose.fov_y_deg = 73.74f;
  const PinholeCamera cam(pose, 256, 192);
  const auto truth = test::built("truth", scene);
  const auto th = test::trace_primary(*truth, cam);
  std::size_t hit = 0;
  for (const Hit& h : th) hit += h.hit() ? 1 : 0;
  EXPECT_GT(double(hit) / double(th.size()), 0.99) << "an interior view hits geometry almost everywhere";

  const glm::vec3 light(0.f, 5.f, 0.f);
  const RayImage shadow = make_shadow_rays(scene, th, cam.width(), cam.height(), cam.origin(), light);
  const auto ts = test::trace_occluded(*truth, shadow);
  for (const std::string name : {"embree-single", "embree-packet16"}) {
    SCOPED_TRACE(name);
    const auto embree = test::built(name, scene);
    const test::Agreement a = test::compare(th, test::trace_primary(*embree, cam));
    // Sibenik has 217 duplicated and many coplanar overlapping triangles: where two of them lie
    // at the same point, either is a correct closest hit (a tie, see same_point()).
    // measured 1.0
    EXPECT_GE(a.with_ties(), 0.9998) << a.same << " same, " << a.ties << " ties of " << a.rays;
    // measured 0.99819-0.99868 (ties)
    EXPECT_GE(a.strict(), 0.9975) << a.same << " same, " << a.ties << " ties of " << a.rays;
    RecordProperty(std::string(name) + "_strict_agreement", std::to_string(a.strict()));

    const auto es = test::trace_occluded(*embree, shadow);
    std::size_t active = 0, agree = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (!shadow.rays[i].active()) continue;
      ++active;
      agree += ts[i] == es[i] ? 1 : 0;
    }
    ASSERT_GT(active, th.size() / 4);
    // measured 1.0
    EXPECT_GE(double(agree) / double(active), 0.9998) << agree << " of " << active;
  }
}

}  // namespace
}  // namespace oqbench
