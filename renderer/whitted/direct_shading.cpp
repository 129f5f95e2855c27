#include "renderer/whitted/direct_shading.hpp"

#include "renderer/shading/phong.hpp"

#include <tbb/parallel_for.h>

namespace oqbench {

RgbImage shade_direct(const Scene& scene, const PinholeCamera& camera, const glm::vec3& light,
                      std::span<const Hit> primary, const RayImage* shadow_rays, std::span<const std::uint8_t> occluded,
                      const ShadingParams& shading) {
  RgbImage img;
  img.width = camera.width();
  img.height = camera.height();
  img.pixels.assign(std::size_t(img.width) * std::size_t(img.height), shading.background);
  const bool with_shadows = shadow_rays != nullptr && !occluded.empty();
  tbb::parallel_for(0, img.height, [&](int y) {
    for (int x = 0; x < img.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(img.width) + std::size_t(x);
      const Hit& h = primary[i];
      if (!h.hit()) continue;
      const Material& m = scene.materials[scene.material_ids[h.prim]];
      const SurfacePoint s = surface_point(scene, h, camera.origin());
      const bool lit = with_shadows ? (shadow_rays->rays[i].active() && occluded[i] == 0) : faces_light(s, light);
      const glm::vec3 c = phong(m, s, light, shading.ambient, lit);
      img.pixels[i] = glm::clamp(c, glm::vec3(0.f), glm::vec3(1.f));
    }
  });
  return img;
}

}  // namespace oqbench
