#include "bench/shading.hpp"

#include "renderer/core/secondary_rays.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

namespace oq {

RgbImage shade_direct(const Scene& scene, const PinholeCamera& camera, const glm::vec3& light,
                      std::span<const Hit> primary, const RayImage* shadow_rays,
                      std::span<const std::uint8_t> occluded) {
  RgbImage img;
  img.width = camera.width();
  img.height = camera.height();
  img.pixels.assign(std::size_t(img.width) * std::size_t(img.height), kBackground);
  const bool with_shadows = shadow_rays != nullptr && !occluded.empty();
  tbb::parallel_for(0, img.height, [&](int y) {
    for (int x = 0; x < img.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(img.width) + std::size_t(x);
      const Hit& h = primary[i];
      if (!h.hit()) continue;
      const Material& m = scene.materials[scene.material_ids[h.prim]];
      const glm::vec3 p = hit_position(scene, h);
      const glm::vec3 v = glm::normalize(camera.origin() - p);
      glm::vec3 ng = scene.geometric_normal(h.prim);
      const float ngl = glm::length(ng);
      ng = ngl > 0.f ? ng / ngl : -v;
      if (glm::dot(ng, v) < 0.f) ng = -ng;
      const float w = 1.f - h.u - h.v;
      glm::vec3 n = w * scene.normals[3 * h.prim] + h.u * scene.normals[3 * h.prim + 1] +
                    h.v * scene.normals[3 * h.prim + 2];
      const float nl = glm::length(n);
      n = nl > 0.f ? n / nl : ng;
      if (glm::dot(n, ng) < 0.f) n = -n;
      glm::vec3 c = kAmbient * m.kd;
      const glm::vec3 l = glm::normalize(light - p);
      bool lit = glm::dot(ng, l) > 0.f;
      if (with_shadows) lit = shadow_rays->rays[i].active() && occluded[i] == 0;
      if (lit) {
        c += m.kd * std::max(0.f, glm::dot(n, l));
        if (m.ns > 0.f && (m.ks.x > 0.f || m.ks.y > 0.f || m.ks.z > 0.f)) {
          const glm::vec3 r = glm::reflect(-l, n);
          c += m.ks * std::pow(std::max(0.f, glm::dot(r, v)), m.ns);
        }
      }
      img.pixels[i] = glm::clamp(c, glm::vec3(0.f), glm::vec3(1.f));
    }
  });
  return img;
}

}  // namespace oq
