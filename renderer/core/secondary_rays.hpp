#pragma once
// Secondary ray set-up shared by every method: one rule for the self-intersection offset, so that
// all methods trace exactly the same shadow (and later reflection/refraction) rays.
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/scene.hpp"

#include <glm/glm.hpp>

#include <optional>
#include <span>

namespace oqbench {

// The hit point from the triangle's corners and barycentrics (more accurate than org + t dir).
glm::vec3 hit_position(const Scene& scene, const Hit& hit);

// A hit's point and its unit geometric normal turned to the side `eye` sees; nullopt for a miss
// and for a degenerate triangle (no normal). Where every secondary ray of a primary hit starts.
struct ViewedSurface {
  glm::vec3 p, n;
};
std::optional<ViewedSurface> viewed_surface(const Scene& scene, const Hit& hit, const glm::vec3& eye);

// Offset rule: push p along the geometric normal n (unit, on the side the new ray leaves) by
//   eps = scale * (1e-5 * scene_diagonal + 64 ulp(max |p_i|))
// which is scale-aware (tiny and huge scenes) and never smaller than the float spacing at p.
// `scale` ([render] ray_offset_scale, ShadingParams) is 1 for the exact rule; other values are an
// approximation that trades self-intersection (smaller: shadow acne) against light leaking
// through thin geometry (larger).
float offset_epsilon(const glm::vec3& p, float scene_diagonal, float scale = 1.f);
glm::vec3 offset_origin(const glm::vec3& p, const glm::vec3& unit_normal, float scene_diagonal, float scale = 1.f);

// The shadow ray of one hit seen from `eye` (the rule below), or Ray::inactive() when the hit is a
// miss, on a degenerate triangle, or on a surface facing away from the light as seen from `eye`.
Ray shadow_ray(const Scene& scene, const Hit& hit, const glm::vec3& eye, const glm::vec3& light, float scene_diagonal,
               float offset_scale = 1.f);

// Shadow rays from the primary hits (seen from `eye`) towards the point light: origin offset to the
// viewer's side of the surface, direction = light - origin (not normalised), tnear = 0,
// tfar = 1 - 1e-4 (stops just short of the light). Inactive rays for: pixels whose primary ray
// missed, hits on degenerate triangles, and points whose surface faces away from the light as seen
// from the eye (unlit without a test: the shading knows it from the normals).
RayImage make_shadow_rays(const Scene& scene, std::span<const Hit> primary, int width, int height, const glm::vec3& eye,
                          const glm::vec3& light, float offset_scale = 1.f);

}  // namespace oqbench
