// The MTL -> ray tracing material mapping and its overrides.
#include "renderer/shading/optical_properties.hpp"

#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

Material mtl(int illum, glm::vec3 ks, float ns, glm::vec3 tf = glm::vec3(1.f), float d = 1.f, float ni = 1.f) {
  Material m;
  m.illum = illum;
  m.ks = ks;
  m.ns = ns;
  m.tf = tf;
  m.d = d;
  m.ni = ni;
  return m;
}

TEST(OpticalProperties, DiffuseIsOpaqueAndMatte) {
  const OpticalProperties o = optical_properties(mtl(2, glm::vec3(0.f), 10.f));
  EXPECT_FALSE(o.reflective);
  EXPECT_FALSE(o.refractive);
  EXPECT_EQ(o.direct, 1.f);
  // A Phong highlight alone is no mirror.
  EXPECT_FALSE(optical_properties(mtl(2, glm::vec3(0.5f), 50.f)).reflective);
}

TEST(OpticalProperties, RayTracedMirrors) {
  // illum 3 and opaque illum 5 (Cornell boxes' mirror spheres: Ni defaults to 1) reflect Ks.
  for (int illum : {3, 5}) {
    const OpticalProperties o = optical_properties(mtl(illum, glm::vec3(0.95f), 1000.f));
    EXPECT_TRUE(o.reflective) << illum;
    EXPECT_FALSE(o.refractive) << illum;
    EXPECT_FALSE(o.fresnel) << illum;
    EXPECT_EQ(o.mirror, glm::vec3(0.95f));
  }
  // Reflection by a map, not by ray tracing.
  EXPECT_FALSE(optical_properties(mtl(8, glm::vec3(0.9f), 100.f)).reflective);
  // Ray tracing on, but nothing to reflect.
  EXPECT_FALSE(optical_properties(mtl(3, glm::vec3(0.f), 100.f)).reflective);
}

TEST(OpticalProperties, FresnelGlass) {
  // CornellBox-Sphere's rightSphere: Ks 0.3, Tf 0.1, Ns 200, Ni 2.5, illum 7.
  const OpticalProperties o = optical_properties(mtl(7, glm::vec3(0.3f), 200.f, glm::vec3(0.1f), 1.f, 2.5f));
  EXPECT_TRUE(o.refractive);
  EXPECT_TRUE(o.reflective);
  EXPECT_TRUE(o.fresnel);
  EXPECT_EQ(o.transmission, glm::vec3(0.1f));
  EXPECT_EQ(o.mirror, glm::vec3(1.f));
  EXPECT_EQ(o.ior, 2.5f);
  EXPECT_EQ(o.direct, 1.f);
}

TEST(OpticalProperties, GlassWithoutFresnelAndIndexMatchedGlass) {
  // illum 6 without a highlight: constant weights Ks / Tf.
  const OpticalProperties a = optical_properties(mtl(6, glm::vec3(0.2f), 0.f, glm::vec3(0.7f), 1.f, 1.5f));
  EXPECT_FALSE(a.fresnel);
  EXPECT_EQ(a.mirror, glm::vec3(0.2f));
  EXPECT_EQ(a.transmission, glm::vec3(0.7f));
  EXPECT_TRUE(a.reflective);
  // Sibenik's staklo_zeleno: illum 4, Ks 0.1, Ns 256, Ni 1, green Tf: glossy glass of index 1
  // transmits the filter and reflects nothing (Fresnel R = 0 at an index-matched surface).
  const glm::vec3 green(0.066667f, 0.631373f, 0.07451f);
  const OpticalProperties g = optical_properties(mtl(4, glm::vec3(0.1f), 256.f, green));
  EXPECT_TRUE(g.refractive);
  EXPECT_TRUE(g.fresnel);
  EXPECT_FALSE(g.reflective);
  EXPECT_EQ(g.transmission, green);
  EXPECT_EQ(g.ior, 1.f);
}

TEST(OpticalProperties, DissolveIsStraightTransparency) {
  // Sibenik's staklo_crveno: illum 2, d 0.8, Tf 0.8, Ni 1.
  const OpticalProperties o =
      optical_properties(mtl(2, glm::vec3(0.88f, 0.2f, 0.1f), 256.f, glm::vec3(0.8f), 0.8f, 1.3f));
  EXPECT_TRUE(o.refractive);
  EXPECT_NEAR(o.transmission.x, 0.2f * 0.8f, 1e-6f);
  EXPECT_EQ(o.ior, 1.f);  // a dissolve does not bend light, whatever Ni says
  EXPECT_EQ(o.direct, 0.8f);
  EXPECT_FALSE(o.reflective);
}

TEST(OpticalProperties, Overrides) {
  const OpticalProperties base = optical_properties(mtl(7, glm::vec3(0.3f), 200.f, glm::vec3(0.1f), 1.f, 2.5f));
  MaterialOverride clear;
  clear.transmission = glm::vec3(0.9f);
  clear.ior = 1.5f;
  const OpticalProperties o = apply_override(base, clear);
  EXPECT_EQ(o.transmission, glm::vec3(0.9f));
  EXPECT_EQ(o.ior, 1.5f);
  EXPECT_TRUE(o.fresnel);  // untouched fields keep the mapping
  MaterialOverride opaque;
  opaque.transmission = glm::vec3(0.f);
  opaque.mirror = glm::vec3(0.f);
  const OpticalProperties p = apply_override(base, opaque);
  EXPECT_FALSE(p.refractive);
  EXPECT_FALSE(p.reflective);
  MaterialOverride matched;
  matched.ior = 1.f;
  EXPECT_FALSE(apply_override(base, matched).reflective);  // Fresnel at index 1 reflects nothing
  MaterialOverride mirror;
  mirror.mirror = glm::vec3(0.5f, 0.6f, 0.7f);
  const OpticalProperties d = apply_override(optical_properties(mtl(2, glm::vec3(0.f), 0.f)), mirror);
  EXPECT_TRUE(d.reflective);
  EXPECT_EQ(d.mirror, glm::vec3(0.5f, 0.6f, 0.7f));
}

TEST(OpticalProperties, DefaultRoom) {
  DefaultRoomParams p;
  p.object_triangles = 100;
  const Scene s = make_default_room(p);
  const std::vector<OpticalProperties> o = optical_properties(s);
  ASSERT_EQ(o.size(), s.materials.size());
  for (std::size_t i = 0; i < o.size(); ++i) {
    const std::string& n = s.materials[i].name;
    EXPECT_EQ(o[i].reflective, n == "mirror" || n == "glass") << n;
    EXPECT_EQ(o[i].refractive, n == "glass") << n;
    if (n == "glass") {
      EXPECT_EQ(o[i].ior, 1.5f);
    }
  }
}

}  // namespace
}  // namespace oqbench
