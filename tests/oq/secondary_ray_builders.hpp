#pragma once
// Secondary rays for the OQ method's tests, built on the CPU from hits of the ground truth with the
// shared offset rule (renderer/core/secondary_rays.hpp): camera rays as a RayImage, mirror
// reflections of any ray image's hits, random directions into the hemisphere a ray came from, and
// shadow rays from any ray image's hits.
#include "oq_test_support.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/core/secondary_rays.hpp"

#include <glm/glm.hpp>

#include <span>

namespace oqbench::oq::test {

inline RayImage camera_rays(const PinholeCamera& cam) {
  RayImage rays(cam.width(), cam.height());
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      Ray& r = rays.rays[std::size_t(y) * std::size_t(cam.width()) + std::size_t(x)];
      r.org = cam.origin();
      r.dir = cam.direction(x, y);
      r.tnear = 0.f;
      r.tfar = kInfinity;
    }
  return rays;
}

// The unit geometric normal of the hit triangle on the side `from` lies (false when degenerate).
inline bool incident_normal(const Scene& scene, const Hit& h, const glm::vec3& p, const glm::vec3& from, glm::vec3& n) {
  const glm::vec3 g = scene.geometric_normal(h.prim);
  const float l = glm::length(g);
  if (!(l > 0.f)) return false;
  n = g / l;
  if (glm::dot(n, from - p) < 0.f) n = -n;
  return true;
}

// Mirror rays R = I - 2 (I.N) N at every hit of `in`, offset to the incident side.
inline RayImage reflected(const Scene& scene, const RayImage& in, std::span<const Hit> hits) {
  RayImage out(in.width, in.height);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < out.rays.size(); ++i) {
    if (!in.rays[i].active() || !hits[i].hit()) continue;
    const glm::vec3 p = hit_position(scene, hits[i]);
    glm::vec3 n;
    if (!incident_normal(scene, hits[i], p, in.rays[i].org, n)) continue;
    Ray r;
    r.org = offset_origin(p, n, diag);
    r.dir = glm::reflect(glm::normalize(in.rays[i].dir), n);
    out.rays[i] = r;
  }
  return out;
}

// Random unit directions into the hemisphere of the incident side at every hit of `in`.
inline RayImage scattered(const Scene& scene, const RayImage& in, std::span<const Hit> hits, std::uint32_t seed) {
  RayImage out(in.width, in.height);
  UnitVectors random(seed);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < out.rays.size(); ++i) {
    if (!in.rays[i].active() || !hits[i].hit()) continue;
    const glm::vec3 p = hit_position(scene, hits[i]);
    glm::vec3 n;
    if (!incident_normal(scene, hits[i], p, in.rays[i].org, n)) continue;
    Ray r;
    r.org = offset_origin(p, n, diag);
    r.dir = random.hemisphere(n);
    out.rays[i] = r;
  }
  return out;
}

// make_shadow_rays' rule at every hit of `in`, with each ray's origin as the eye.
inline RayImage shadow_rays_at(const Scene& scene, const RayImage& in, std::span<const Hit> hits,
                               const glm::vec3& light) {
  RayImage out(in.width, in.height);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < out.rays.size(); ++i) {
    if (!in.rays[i].active() || !hits[i].hit()) continue;
    const glm::vec3 p = hit_position(scene, hits[i]);
    glm::vec3 n;
    if (!incident_normal(scene, hits[i], p, in.rays[i].org, n)) continue;
    if (!(glm::dot(n, light - p) > 0.f)) continue;
    Ray r;
    r.org = offset_origin(p, n, diag);
    r.dir = light - r.org;
    r.tfar = 1.f - 1e-4f;
    out.rays[i] = r;
  }
  return out;
}

// Closest hits / occlusion by `caster` (any RayCaster, e.g. truth).
inline std::vector<Hit> closest(RayCaster& caster, const RayImage& rays) {
  std::vector<Hit> hits(rays.rays.size());
  FrameStats s;
  caster.trace_closest(RaySet{RayType::reflection, 0}, rays, hits, s);
  return hits;
}
inline std::vector<std::uint8_t> occluded(RayCaster& caster, const RayImage& rays) {
  std::vector<std::uint8_t> o(rays.rays.size());
  FrameStats s;
  caster.trace_occluded(RaySet{RayType::shadow, 0}, rays, o, s);
  return o;
}

}  // namespace oqbench::oq::test
