#include "renderer/core/sampled_rays.hpp"

#include "renderer/core/secondary_rays.hpp"

namespace oqbench {

Ray sampled_ray(const Scene& scene, const Hit& hit, const glm::vec3& eye, int sample, std::uint64_t pixel,
                const SampleSpec& spec, float tfar, float scene_diagonal, float offset_scale) {
  const std::optional<ViewedSurface> s = viewed_surface(scene, hit, eye);
  if (!s) return Ray::inactive();
  Ray r;
  r.org = offset_origin(s->p, s->n, scene_diagonal, offset_scale);
  r.dir = sampled_direction(s->n, sample, pixel, spec);
  r.tnear = 0.f;
  r.tfar = tfar;
  return r;
}

RayImage make_sampled_rays(const Scene& scene, std::span<const Hit> primary, int width, int height,
                           const glm::vec3& eye, int sample, const SampleSpec& spec, float tfar, float offset_scale) {
  RayImage out(width, height);
  const float diag = scene.bounds().diagonal();
  for (std::size_t i = 0; i < out.rays.size(); ++i)
    out.rays[i] = sampled_ray(scene, primary[i], eye, sample, i, spec, tfar, diag, offset_scale);
  return out;
}

}  // namespace oqbench
