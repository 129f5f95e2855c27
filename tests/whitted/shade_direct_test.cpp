// renderer/whitted/direct_shading.cpp's direct shading calls renderer/shading's Phong per pixel with the right
// lit rule.
#include "reference/reference_casters.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/shading/phong.hpp"
#include "renderer/whitted/direct_shading.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

// The wiring of shade_direct (which pixels are lit, clamping, ambient) against phong() called per
// pixel. It checks that the two agree, not that either is right: the independent check of the
// formulas is ShadingByHand (tests/bench/shading_by_hand_test.cpp, pixels computed by hand).
TEST(ShadeDirect, WiresPhongPerPixel) {
  DefaultRoomParams p;
  p.object_triangles = 500;
  const Scene scene = make_default_room(p);
  const PinholeCamera camera(default_room_camera(), 64, 48);
  const glm::vec3 light = default_room_light();
  auto caster = make_reference_caster("embree-single");
  caster->build(scene);
  std::vector<Hit> hits(64 * 48);
  FrameStats st;
  caster->trace_primary(camera, hits, st);
  const RayImage shadow = make_shadow_rays(scene, hits, 64, 48, camera.origin(), light);
  std::vector<std::uint8_t> occ(hits.size());
  caster->trace_occluded(RaySet{RayType::shadow, 0}, shadow, occ, st);
  for (bool with_shadows : {false, true}) {
    const RgbImage ref =
        shade_direct(scene, camera, light, hits, with_shadows ? &shadow : nullptr,
                     with_shadows ? std::span<const std::uint8_t>(occ) : std::span<const std::uint8_t>());
    std::size_t lit = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (!hits[i].hit()) continue;
      const SurfacePoint s = surface_point(scene, hits[i], camera.origin());
      const bool l = with_shadows ? shadow.rays[i].active() && occ[i] == 0 : faces_light(s, light);
      lit += l;
      const glm::vec3 c = glm::clamp(phong(scene.materials[scene.material_ids[hits[i].prim]], s, light, kAmbient, l),
                                     glm::vec3(0.f), glm::vec3(1.f));
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(c[k], ref.pixels[i][k], 1e-6f) << i;
    }
    EXPECT_GT(lit, hits.size() / 2);
  }
}

}  // namespace
}  // namespace oqbench
