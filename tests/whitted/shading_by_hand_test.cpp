// An independent check of shading: pixels of a two-quad scene (a diffuse floor and a mirror)
// computed here by hand, from the formulas of the docs (Phong with ambient 0.1, a mirror weight of
// Ks for MTL illum 3, the background colour for a miss), not by calling the shading code; every
// method, and the OQ method's GPU frame path with one mirror bounce, must give them.
#include "reference/reference_casters.hpp"
#include "renderer/oq/oq_method.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace oqbench {
namespace {

const glm::vec3 kKd(0.5f, 0.4f, 0.3f);
const glm::vec3 kLight(1.f, 3.f, 0.f);

Scene two_quads() {
  Scene s;
  Material floor;
  floor.name = "floor";
  floor.kd = kKd;
  Material mirror;
  mirror.name = "mirror";
  mirror.kd = glm::vec3(0.f);
  mirror.ks = glm::vec3(0.8f);
  mirror.illum = 3;  // reflection, weight Ks, no Fresnel
  const std::uint32_t f = add_material(s, floor), m = add_material(s, mirror);
  add_quad(s, {-5, 0, -5}, {5, 0, -5}, {5, 0, 5}, {-5, 0, 5}, {0, 1, 0}, f);
  add_quad(s, {3, 0.5f, -2}, {3, 0.5f, 2}, {3, 4, 2}, {3, 4, -2}, {-1, 0, 0}, m);
  s.name = "two-quads";
  return s;
}

// One-pixel cameras: the pixel's ray is the forward direction exactly.
PinholeCamera one_pixel(glm::vec3 position, glm::vec3 forward, glm::vec3 up) {
  CameraPose p;
  p.position = position;
  p.forward = forward;
  p.up = up;
  p.near = 0.01f;
  p.far = 100.f;
  return PinholeCamera(p, 1, 1);
}

struct Expected {
  const char* what;
  PinholeCamera camera;
  glm::vec3 colour;
};

std::vector<Expected> cases() {
  // Straight down at (0, 0, 0): l = (1, 3, 0) / sqrt(10), n.l = 3 / sqrt(10), no specular (Ks = 0).
  const glm::vec3 floor = kKd * (0.1f + 3.f / std::sqrt(10.f));
  // Towards +x, 0.2 down per unit: the mirror at (3, 1.4, 0), reflected along (-1, -0.2, 0) to the
  // floor at (-4, 0, 0), where l = (5, 3, 0) / sqrt(34): 0.8 x the floor's Phong there (the
  // mirror's own term is 0: kd = 0, Ns = 0).
  const glm::vec3 mirrored = 0.8f * kKd * (0.1f + 3.f / std::sqrt(34.f));
  return {{"floor", one_pixel({0, 2, 0}, {0, -1, 0}, {0, 0, -1}), floor},
          {"mirror", one_pixel({0, 2, 0}, {1, -0.2f, 0}, {0, 1, 0}), mirrored},
          {"miss", one_pixel({0, 2, 0}, {0, 1, 0}, {0, 0, -1}), glm::vec3(0.05f, 0.05f, 0.08f)}};
}

TEST(ShadingByHand, EveryMethodGivesTheHandComputedPixels) {
  const Scene scene = two_quads();
  WhittedParams params;
  params.max_depth = 2;
  const WhittedTracer tracer(scene, optical_properties(scene), kLight, params);
  for (const std::string name : {"truth", "embree-single", "embree-packet16", "oq"}) {
    std::unique_ptr<RayCaster> m;
    if (name == "oq") {
      oq::OqParams p;
      p.gl_debug = true;
      m = std::make_unique<oq::OqMethod>(p);
    } else {
      m = make_reference_caster(name);
    }
    m->build(scene);
    for (const Expected& e : cases()) {
      const RgbImage img = render_whitted(*m, tracer, e.camera);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(img.pixels[0][c], e.colour[c], 1e-5f) << name << " " << e.what << " channel " << c;
    }
  }
}

// The GPU frame path (8-bit output) with one mirror bounce.
TEST(ShadingByHand, FramePathGivesTheHandComputedPixels) {
  const Scene scene = two_quads();
  oq::OqParams p;
  p.gl_debug = true;
  p.frame_reflections = 1;
  oq::OqMethod oq(p);
  oq.build(scene);
  for (const Expected& e : cases()) {
    FrameStats s;
    const RgbImage img = oq.render_frame(e.camera, kLight, s);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(img.pixels[0][c], e.colour[c], 0.5f / 255.f + 1e-6f) << e.what << " channel " << c;
  }
}

}  // namespace
}  // namespace oqbench
