#pragma once
// Helpers of the OQ method's GL tests: running `oq` and `truth` on the same rays and comparing.
#include "evaluation/metrics.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/oq/oq_method.hpp"
#include "renderer/scene/obj_loader.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

namespace oqbench::oq::test {

// The project-wide test helpers (tests/test_support.hpp) under the same test:: name.
using namespace oqbench::test;

struct Agreement {
  std::size_t rays = 0;    // compared rays (active ones for secondary rays)
  std::size_t agree = 0;   // same triangle (or same occlusion)
  std::size_t ties = 0;    // different triangles hit at the same distance (coplanar overlapping or
                           // duplicate triangles, or a shared edge): either answer is right
  std::size_t t_off = 0;   // same triangle but t off by more than 1e-4 relative
  double t_rel_max = 0.0;  // max |t - t_truth| / t_truth over the rays both hit (frames.csv's t_rel_err_max)
  double fraction() const { return rays ? double(agree) / double(rays) : 1.0; }
  double fraction_with_ties() const { return rays ? double(agree + ties) / double(rays) : 1.0; }
};

inline Agreement compare_hits(std::span<const Hit> oq, std::span<const Hit> truth) {
  Agreement g;
  for (std::size_t i = 0; i < oq.size(); ++i) {
    ++g.rays;
    const Hit& a = oq[i];
    const Hit& b = truth[i];
    if (a.hit() && b.hit())
      g.t_rel_max = std::max(g.t_rel_max, std::abs(double(a.t) - double(b.t)) / (b.t > 0.f ? double(b.t) : 1.0));
    if (a.prim == b.prim) {
      ++g.agree;
      if (a.hit() && std::abs(a.t - b.t) > 1e-4f * std::max(1.f, std::abs(b.t))) ++g.t_off;
    } else if (a.hit() && b.hit() && std::abs(a.t - b.t) <= 1e-5f * std::max(1.f, b.t)) {
      ++g.ties;
    }
  }
  return g;
}

inline Agreement compare_occlusion(const RayImage& rays, std::span<const std::uint8_t> a,
                                   std::span<const std::uint8_t> b) {
  Agreement g;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rays.rays[i].active()) {
      EXPECT_EQ(a[i], 0) << "an inactive ray was reported occluded at " << i;
      continue;
    }
    ++g.rays;
    g.agree += a[i] == b[i];
  }
  return g;
}

// Sibenik from ../shared/scenes, loaded once per test binary (check OQ_REQUIRE_FILE first), and
// a view inside its nave, looking down it towards the altar.
inline const Scene& sibenik() {
  static const Scene scene = load_obj(shared_scenes_dir() / "sibenik" / "sibenik.obj");
  return scene;
}
inline PinholeCamera sibenik_nave_camera(int w, int h) {
  CameraPose pose;
  pose.position = {-18.f, -10.f, 0.f};
  pose.forward = {1.f, 0.1f, 0.f};
  pose.fov_y_deg = 60.f;
  return PinholeCamera(pose, w, h);
}

// Small leaves and patches, and a debug context: a GL error aborts in the call that caused it.
// The view of make_grid_scene that the OQ tests use: from above one corner towards the centre.
inline PinholeCamera grid_camera(int w, int h) {
  CameraPose pose;
  pose.position = {0.3f, 1.2f, 2.2f};
  pose.forward = glm::vec3(0.f) - pose.position;
  pose.fov_y_deg = 55.f;
  return PinholeCamera(pose, w, h);
}

// The view of make_random_soup's unit cube the degenerate-triangle tests use: from in front of it,
// straight down -z.
inline PinholeCamera soup_front_camera(int w, int h) {
  CameraPose pose;
  pose.position = {0.5f, 0.5f, 2.4f};
  pose.forward = {0.f, 0.f, -1.f};
  pose.fov_y_deg = 45.f;
  return PinholeCamera(pose, w, h);
}

inline OqParams test_params() {
  OqParams p;
  p.gl_debug = true;
  return p;
}
inline OqParams small_params() {
  OqParams p = test_params();
  p.max_leaf_triangles = 4;
  p.sph_depth = 3;
  return p;
}

// A truth caster for `scene` (built).
inline std::unique_ptr<RayCaster> truth_for(const Scene& scene) {
  auto t = make_reference_caster("truth");
  t->build(scene);
  return t;
}

// Fraction of the active rays whose hits agree as evaluation/metrics.hpp's same_hit (same triangle, both
// missing, or a tie at the same distance); 1 when none is active.
inline double active_hit_agreement(const RayImage& rays, std::span<const Hit> a, std::span<const Hit> b) {
  std::size_t active = 0, same = 0;
  for (std::size_t i = 0; i < rays.rays.size(); ++i) {
    if (!rays.rays[i].active()) {
      EXPECT_FALSE(a[i].hit()) << "an inactive ray hit something at " << i;
      continue;
    }
    ++active;
    same += same_hit(a[i], b[i]) ? 1 : 0;
  }
  return active ? double(same) / double(active) : 1.0;
}

// `b` appended to `a` (its triangles after a's, its materials after a's).
// make_grid_scene(6) scaled by `scale` and moved by (3, -2, 5) x scale, and grid_camera's view of
// it (near and far scaled too), for the tiny and huge scene tests.
struct ScaledGrid {
  Scene scene;
  CameraPose pose;
};
inline ScaledGrid scaled_grid(float scale) {
  const glm::vec3 offset = glm::vec3(3.f, -2.f, 5.f) * scale;
  ScaledGrid g{transformed(make_grid_scene(6), scale, offset), CameraPose{}};
  g.pose.position = glm::vec3(0.3f, 1.2f, 2.2f) * scale + offset;
  g.pose.forward = offset - g.pose.position;
  g.pose.fov_y_deg = 55.f;
  g.pose.near = 0.01f * scale;
  g.pose.far = 1000.f * scale;
  return g;
}

// scaled_grid(scale)'s view moved, for the tests that cast a second camera pose.
inline CameraPose scaled_grid_moved_pose(const ScaledGrid& g, float scale) {
  CameraPose moved = g.pose;
  const glm::vec3 offset = glm::vec3(3.f, -2.f, 5.f) * scale;
  moved.position = glm::vec3(-0.5f, 1.0f, 2.0f) * scale + offset;
  moved.forward = offset - moved.position;
  return moved;
}

inline Scene merged(Scene a, const Scene& b) {
  const auto base = std::uint32_t(a.materials.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  if (!a.texcoords.empty() || !b.texcoords.empty()) a.texcoords.resize(a.positions.size());
  for (std::uint32_t m : b.material_ids) a.material_ids.push_back(base + m);
  a.materials.insert(a.materials.end(), b.materials.begin(), b.materials.end());
  a.name += "+" + b.name;
  return a;
}

// Deterministic unit vectors (mt19937 is fully specified; its bits are mapped by hand, since the
// standard leaves the distributions to the implementation).
class UnitVectors {
 public:
  explicit UnitVectors(std::uint32_t seed) : rng_(seed) {}
  float uniform() { return float(rng_() >> 8) * 0x1p-24f; }  // [0, 1)
  glm::vec3 next() {
    for (;;) {
      const glm::vec3 v(2.f * uniform() - 1.f, 2.f * uniform() - 1.f, 2.f * uniform() - 1.f);
      const float l2 = glm::dot(v, v);
      if (l2 > 1e-4f && l2 <= 1.f) return v / std::sqrt(l2);
    }
  }
  // A unit vector in the hemisphere around unit n.
  glm::vec3 hemisphere(const glm::vec3& n) {
    const glm::vec3 v = next();
    return glm::dot(v, n) < 0.f ? -v : v;
  }

 private:
  std::mt19937 rng_;
};

// Primary hits of `camera` by `caster`.
inline std::vector<Hit> primary_hits(RayCaster& caster, const PinholeCamera& camera) {
  std::vector<Hit> hits(std::size_t(camera.width()) * std::size_t(camera.height()));
  FrameStats s;
  caster.trace_primary(camera, hits, s);
  return hits;
}

// Truth's direct light with shadows, the reference of the OQ method's frame: truth's primary hits
// of `camera`, the shadow rays from them to `light` (make_shadow_rays) and their occlusion.
struct TruthDirect {
  std::vector<Hit> primary;
  RayImage shadows;
  std::vector<std::uint8_t> occluded;

  // Its image (shade_direct), with `shading`'s parameters.
  RgbImage image(const Scene& scene, const PinholeCamera& camera, const glm::vec3& light,
                 const ShadingParams& shading = {}) const {
    return shade_direct(scene, camera, light, primary, &shadows, occluded, shading);
  }
};

inline TruthDirect truth_direct(const Scene& scene, RayCaster& truth, const PinholeCamera& camera,
                                const glm::vec3& light) {
  TruthDirect d;
  d.primary = primary_hits(truth, camera);
  d.shadows = make_shadow_rays(scene, d.primary, camera.width(), camera.height(), camera.origin(), light);
  d.occluded.resize(d.shadows.rays.size());
  FrameStats s;
  truth.trace_occluded(RaySet{RayType::shadow, 0}, d.shadows, d.occluded, s);
  return d;
}

}  // namespace oqbench::oq::test
