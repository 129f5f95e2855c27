// Every Embree packet variant gives the same answers as embree-single: primary hits, closest hits
// of arbitrary ray images with inactive rays, and shadow rays, on procedural scenes at odd
// resolutions (partial packets and tiles), including huge and tiny scenes.
#include "reference_test_support.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

struct Case {
  const char* label;
  Scene scene;
  CameraPose pose;
  glm::vec3 light;
};

CameraPose look(glm::vec3 from, glm::vec3 at, float fov = 60.f) {
  CameraPose p;
  p.position = from;
  p.forward = at - from;
  p.fov_y_deg = fov;
  return p;
}

// The same case scaled and moved: positions, camera and light alike.
Case scaled(const char* label, const Case& c, float scale, glm::vec3 offset) {
  CameraPose p = c.pose;
  p.position = scale * p.position + offset;
  return {label, transformed(c.scene, scale, offset), p, scale * c.light + offset};
}

std::vector<Case> cases() {
  std::vector<Case> v;
  v.push_back({"grid", make_grid_scene(12), look({0.3f, 1.2f, 1.8f}, {0.f, 0.f, 0.f}), {0.5f, 2.f, 0.5f}});
  v.push_back({"soup",
               make_random_soup(2000, 3, 0.05f),
               look({0.5f, 0.6f, 2.2f}, {0.5f, 0.5f, 0.5f}, 45.f),
               {1.5f, 2.f, 1.5f}});
  v.push_back({"sphere",
               make_uv_sphere(48, 24, glm::vec3(0.f), 1.f),
               look({0.3f, 0.5f, 1.6f}, {0.f, 0.f, 0.f}),
               {3.f, 3.f, 3.f}});
  v.push_back({"room", make_box_room(4.f), look({1.1f, 0.6f, 1.7f}, {-0.3f, -0.4f, 0.f}, 90.f), {0.3f, 1.5f, -0.4f}});
  v.push_back(scaled("grid-huge", v[0], 1e6f, {3e6f, -2e6f, 5e5f}));
  v.push_back(scaled("grid-tiny", v[0], 1e-4f, {2e-4f, 1e-4f, -3e-4f}));
  v.push_back(scaled("soup-huge", v[1], 1e6f, {-4e6f, 1e6f, 2e6f}));
  v.push_back(scaled("soup-tiny", v[1], 1e-4f, {1e-4f, -2e-4f, 3e-5f}));
  return v;
}

constexpr int kW = 61, kH = 37;  // neither a multiple of the packet blocks nor of the tiles

// Same triangle with the same t and barycentrics, except for ties: two triangles at the same
// point of the ray (a shared edge or vertex, where rounding in the huge and tiny scenes puts
// some pixel rays), of which single rays and packets may report either. Ties must be rare.
void expect_same_hits(const std::vector<Hit>& ref, const std::vector<Hit>& got, const std::string& what) {
  std::size_t ties = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (ref[i].prim != got[i].prim) {
      if (test::same_point(ref[i], got[i])) {
        ++ties;
        continue;
      }
      ADD_FAILURE() << what << " ray " << i << ": " << ref[i].prim << " t " << ref[i].t << " vs " << got[i].prim
                    << " t " << got[i].t;
      continue;
    }
    if (!ref[i].hit()) continue;
    EXPECT_NEAR(got[i].t, ref[i].t, 1e-6f * ref[i].t) << what << " ray " << i;
    EXPECT_NEAR(got[i].u, ref[i].u, 1e-5f) << what << " ray " << i;
    EXPECT_NEAR(got[i].v, ref[i].v, 1e-5f) << what << " ray " << i;
  }
  EXPECT_LE(ties, ref.size() / 500) << what;
}

TEST(EmbreeAgreement, PrimaryHitsOfEveryVariantMatchSingleRays) {
  for (const bool robust : {true, false}) {
    ReferenceOptions options;
    options.embree_robust = robust;
    for (const Case& c : cases()) {
      const std::string label = std::string(c.label) + (robust ? " robust" : " default mode");
      const PinholeCamera cam(c.pose, kW, kH);
      const auto single = test::built("embree-single", c.scene, options);
      EXPECT_EQ(single->build_info().at("embree_robust"), robust ? 1.0 : 0.0);
      const auto ref = test::trace_primary(*single, cam);
      std::size_t hits = 0;
      for (const Hit& h : ref) hits += h.hit() ? 1 : 0;
      EXPECT_GT(hits, ref.size() / 4) << label << ": the camera should see the scene";
      for (const std::string& name : test::embree_names()) {
        const auto caster = test::built(name, c.scene, options);
        expect_same_hits(ref, test::trace_primary(*caster, cam), label + " " + name);
      }
    }
  }
}

// Rays of the primary camera with a window [tnear, tfar] and every 5th ray inactive.
RayImage windowed_rays(const PinholeCamera& cam, float tnear, float tfar) {
  RayImage img(cam.width(), cam.height());
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(cam.width()) + std::size_t(x);
      if (i % 5 == 2) continue;
      // Non-unit directions: t is along the given direction.
      img.rays[i] = Ray{cam.origin(), tnear, 2.f * cam.direction(x, y), tfar};
    }
  return img;
}

TEST(EmbreeAgreement, ClosestHitsOfRayImagesMatchSingleRays) {
  for (const Case& c : cases()) {
    const PinholeCamera cam(c.pose, kW, kH);
    const float d = c.scene.bounds().diagonal();
    const RayImage rays = windowed_rays(cam, 0.1f * d, 0.6f * d);
    const auto single = test::built("embree-single", c.scene);
    const auto ref = test::trace_closest(*single, rays);
    for (std::size_t i = 0; i < ref.size(); ++i) {
      if (!rays.rays[i].active()) {
        EXPECT_FALSE(ref[i].hit());
      }
      if (ref[i].hit()) {
        EXPECT_GE(ref[i].t, rays.rays[i].tnear);
        EXPECT_LE(ref[i].t, rays.rays[i].tfar);
      }
    }
    for (const std::string& name : test::embree_names()) {
      const auto caster = test::built(name, c.scene);
      expect_same_hits(ref, test::trace_closest(*caster, rays), std::string(c.label) + " " + name);
    }
  }
}

TEST(EmbreeAgreement, ShadowRaysMatchSingleRays) {
  for (const Case& c : cases()) {
    const PinholeCamera cam(c.pose, kW, kH);
    const auto single = test::built("embree-single", c.scene);
    const auto primary = test::trace_primary(*single, cam);
    const RayImage shadow = make_shadow_rays(c.scene, primary, kW, kH, cam.origin(), c.light);
    const auto ref = test::trace_occluded(*single, shadow);
    std::size_t active = 0, occluded = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      active += shadow.rays[i].active() ? 1 : 0;
      occluded += ref[i];
      EXPECT_LE(ref[i], 1);
      if (!shadow.rays[i].active()) {
        EXPECT_EQ(ref[i], 0);
      }
    }
    EXPECT_GT(active, 0u) << c.label;
    for (const std::string& name : test::embree_names()) {
      const auto caster = test::built(name, c.scene);
      const auto got = test::trace_occluded(*caster, shadow);
      std::size_t differ = 0;
      for (std::size_t i = 0; i < ref.size(); ++i) differ += got[i] != ref[i] ? 1 : 0;
      EXPECT_EQ(differ, 0u) << c.label << " " << name << " (" << occluded << " of " << active << " occluded)";
    }
  }
}

}  // namespace
}  // namespace oqbench
