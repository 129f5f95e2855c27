// The reflection/refraction split at a hit, entering and leaving an object.
#include "renderer/shading/scatter.hpp"

#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/shading/fresnel.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace oqbench {
namespace {

// One big triangle in the plane z = 0 whose front (outward side) is +z, with an optionally tilted
// shading normal.
Scene plane_scene(glm::vec3 shading_normal = glm::vec3(0.f, 0.f, 1.f)) {
  Scene s;
  Material m;
  m.name = "glass";
  const std::uint32_t id = add_material(s, m);
  add_triangle(s, {-10.f, -10.f, 0.f}, {10.f, -10.f, 0.f}, {0.f, 10.f, 0.f}, shading_normal, shading_normal,
               shading_normal, id);
  return s;
}

// The surface point hit by a ray of direction `dir` that reaches the triangle at its barycentre.
SurfacePoint hit_from(const Scene& s, glm::vec3 dir) {
  Hit h;
  h.prim = 0;
  h.u = h.v = 1.f / 3.f;
  h.t = 1.f;
  const glm::vec3 p = hit_position(s, h);
  return surface_point(s, h, p - 2.f * dir);
}

OpticalProperties glass(float ior, bool fresnel = true) {
  OpticalProperties o;
  o.mirror = glm::vec3(1.f);
  o.transmission = glm::vec3(0.9f);
  o.ior = ior;
  o.fresnel = fresnel;
  finish(o);
  return o;
}

glm::vec3 at_angle(double theta, float z_sign) {
  return glm::vec3(float(std::sin(theta)), 0.f, z_sign * float(std::cos(theta)));
}

TEST(Scatter, EnteringFromTheOutwardSide) {
  const Scene s = plane_scene();
  const glm::vec3 d = glm::normalize(glm::vec3(0.5f, 0.f, -1.f));
  const Scatter sc = scatter(d, hit_from(s, d), glass(1.5f));
  EXPECT_TRUE(sc.entering);
  EXPECT_EQ(sc.n1, 1.f);
  EXPECT_EQ(sc.n2, 1.5f);
  EXPECT_EQ(sc.incident_side, glm::vec3(0.f, 0.f, 1.f));
  EXPECT_GT(sc.reflect_dir.z, 0.f);
  EXPECT_LT(sc.refract_dir.z, 0.f);
  const float cos_i = -d.z;
  const float r = fresnel_dielectric(cos_i, 1.f, 1.5f);
  EXPECT_NEAR(sc.fresnel, r, 1e-6f);
  EXPECT_NEAR(sc.reflect_weight.x, r, 1e-6f);
  EXPECT_NEAR(sc.refract_weight.x, 0.9f * (1.f - r), 1e-6f);
  // Snell: sin t = sin i / 1.5, bent towards the normal.
  EXPECT_NEAR(sc.refract_dir.x, d.x / 1.5f, 1e-6f);
}

TEST(Scatter, LeavingAgainstTheOutwardSide) {
  const Scene s = plane_scene();
  const glm::vec3 d = glm::normalize(glm::vec3(0.3f, 0.f, 1.f));  // from inside (z < 0) out
  const Scatter sc = scatter(d, hit_from(s, d), glass(1.5f));
  EXPECT_FALSE(sc.entering);
  EXPECT_EQ(sc.n1, 1.5f);
  EXPECT_EQ(sc.n2, 1.f);
  EXPECT_EQ(sc.incident_side, glm::vec3(0.f, 0.f, -1.f));
  EXPECT_LT(sc.reflect_dir.z, 0.f);                  // stays inside
  EXPECT_GT(sc.refract_dir.z, 0.f);                  // leaves
  EXPECT_NEAR(sc.refract_dir.x, 1.5f * d.x, 1e-6f);  // bent away from the normal
  EXPECT_FALSE(sc.total_internal_reflection);
}

TEST(Scatter, TotalInternalReflectionOnTheWayOut) {
  const Scene s = plane_scene();
  const double crit = *critical_angle(1.5, 1.0);
  for (double delta : {-1e-3, 1e-3, 0.3}) {
    const glm::vec3 d = at_angle(crit + delta, 1.f);
    const Scatter f = scatter(d, hit_from(s, d), glass(1.5f));
    const bool tir = delta > 0.0;
    EXPECT_EQ(f.total_internal_reflection, tir) << delta;
    if (tir) {
      EXPECT_EQ(f.refract_weight, glm::vec3(0.f));
      EXPECT_EQ(f.reflect_weight, glm::vec3(1.f));  // R = 1
    } else {
      EXPECT_GT(f.refract_weight.x, 0.f);
      EXPECT_LT(f.reflect_weight.x, 1.f);
    }
    // Without Fresnel weighting the transmitted share is reflected instead (capped at 1).
    OpticalProperties plain = glass(1.5f, false);
    plain.mirror = glm::vec3(0.05f);
    finish(plain);
    const Scatter p = scatter(d, hit_from(s, d), plain);
    EXPECT_EQ(p.total_internal_reflection, tir);
    EXPECT_NEAR(p.reflect_weight.x, tir ? 0.95f : 0.05f, 1e-6f);
    EXPECT_NEAR(p.refract_weight.x, tir ? 0.f : 0.9f, 1e-6f);
  }
  // Entering never reflects totally, however grazing.
  const glm::vec3 d = at_angle(1.55, -1.f);
  EXPECT_FALSE(scatter(d, hit_from(s, d), glass(1.5f)).total_internal_reflection);
}

TEST(Scatter, IndexOneLeavesRaysUnbentBothWays) {
  const Scene s = plane_scene();
  for (float z : {-1.f, 1.f}) {
    const glm::vec3 d = glm::normalize(glm::vec3(0.7f, 0.2f, z));
    const Scatter sc = scatter(d, hit_from(s, d), glass(1.f));
    EXPECT_EQ(sc.refract_dir, d);
    EXPECT_EQ(sc.reflect_weight, glm::vec3(0.f));  // an index-matched surface reflects nothing
    EXPECT_NEAR(sc.refract_weight.x, 0.9f, 1e-6f);
  }
}

TEST(Scatter, ShadingNormalNeverSendsARayToTheWrongSide) {
  // A shading normal tilted by 60 degrees: a grazing ray would reflect below the triangle and
  // refract back out in front of it; the geometric normal is used instead.
  const Scene s = plane_scene(glm::normalize(glm::vec3(std::sqrt(3.f), 0.f, 1.f)));
  const glm::vec3 d = glm::normalize(glm::vec3(1.f, 0.f, -0.2f));
  const Scatter sc = scatter(d, hit_from(s, d), glass(1.5f));
  EXPECT_GT(sc.reflect_dir.z, 0.f);
  EXPECT_LT(sc.refract_dir.z, 0.f);
  EXPECT_NEAR(sc.reflect_dir.x, d.x, 1e-6f);  // the geometric mirror direction
  // A mild tilt is used as it is (smooth refraction on tessellated spheres).
  const glm::vec3 tilt = glm::normalize(glm::vec3(0.1f, 0.f, 1.f));
  const Scene m = plane_scene(tilt);
  const glm::vec3 d2(0.f, 0.f, -1.f);
  const Scatter sm = scatter(d2, hit_from(m, d2), glass(1.5f));
  EXPECT_NEAR(glm::length(sm.reflect_dir - reflect(d2, tilt)), 0.f, 1e-6f);
}

TEST(Scatter, OpaqueMirrorReflectsItsWeight) {
  const Scene s = plane_scene();
  OpticalProperties o;
  o.mirror = glm::vec3(0.9f, 0.8f, 0.7f);
  finish(o);
  const glm::vec3 d = glm::normalize(glm::vec3(0.2f, 0.1f, -1.f));
  const Scatter sc = scatter(d, hit_from(s, d), o);
  EXPECT_EQ(sc.reflect_weight, o.mirror);
  EXPECT_EQ(sc.refract_weight, glm::vec3(0.f));
  EXPECT_NEAR(glm::length(sc.reflect_dir - glm::vec3(d.x, d.y, -d.z)), 0.f, 1e-6f);
}

// The thesis's front-face-only refraction ([shading] refraction = "front_only"): a ray leaving the
// object goes on unbent with its whole transmitted share, even past the critical angle; a ray
// entering refracts as in the exact mode.
TEST(Scatter, FrontFaceOnlyLeavesUnbent) {
  const Scene s = plane_scene();
  const glm::vec3 out = glm::normalize(at_angle(1.2, 1.f));  // leaving past the critical angle of 1.5
  const Scatter exact = scatter(out, hit_from(s, out), glass(1.5f));
  EXPECT_TRUE(exact.total_internal_reflection);
  const Scatter front = scatter(out, hit_from(s, out), glass(1.5f), false);
  EXPECT_FALSE(front.entering);
  EXPECT_FALSE(front.total_internal_reflection);
  EXPECT_EQ(front.refract_dir, out);
  EXPECT_EQ(front.refract_weight, glm::vec3(0.9f));
  EXPECT_EQ(front.reflect_weight, glm::vec3(0.f));
  const glm::vec3 in = glm::normalize(glm::vec3(0.5f, 0.f, -1.f));
  const Scatter a = scatter(in, hit_from(s, in), glass(1.5f), false), b = scatter(in, hit_from(s, in), glass(1.5f));
  EXPECT_EQ(a.refract_dir, b.refract_dir);
  EXPECT_EQ(a.refract_weight, b.refract_weight);
  EXPECT_EQ(a.reflect_weight, b.reflect_weight);
}

}  // namespace
}  // namespace oqbench
