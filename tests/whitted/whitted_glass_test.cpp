// Rays through glass objects: entering through the front face and leaving through the back face,
// with the offset rule, the inside/outside decision and Snell's law working together (the
// thesis's Whitted images showed artefacts exactly there).
#include "reference/reference_casters.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/mesh_builder.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "renderer/shading/fresnel.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace oqbench {
namespace {

Material glass_material(float ior) {
  Material m;
  m.name = "glass";
  m.kd = glm::vec3(0.f);
  m.ks = glm::vec3(0.1f);
  m.ns = 100.f;
  m.tf = glm::vec3(1.f);
  m.ni = ior;
  m.illum = 7;
  return m;
}

WhittedParams refraction_only(int depth) {
  WhittedParams p;
  p.max_depth = depth;
  p.reflection = false;  // follow the transmitted chain only
  p.shadows = false;
  p.min_throughput = 1e-6f;
  return p;
}

// The closest-hit set of `type` at `bounce`.
const RayTreeSet& set_of(const RayTree& tree, RayType type, int bounce) {
  const auto i = tree.find(type, bounce);
  if (!i) throw std::runtime_error("no such set");
  return tree.sets[*i];
}

// A glass slab |z| <= 0.1, 20 x 20 wide; rays come from z = 1 towards -z at several angles.
TEST(WhittedGlass, SlabShiftsButDoesNotBendARay) {
  Scene scene;
  add_box(scene, {-10.f, -10.f, -0.1f}, {10.f, 10.f, 0.1f}, add_material(scene, glass_material(1.5f)));
  const std::vector<double> angles = {0.0, 0.2, 0.5, 0.9, 1.2, 1.45};
  RayImage rays(int(angles.size()), 1);
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double a = angles[i];
    rays.rays[i].org = glm::vec3(0.f, 0.3f, 1.f);
    rays.rays[i].dir = glm::vec3(float(std::sin(a)), 0.f, float(-std::cos(a)));
    rays.rays[i].tnear = 0.f;
    rays.rays[i].tfar = kInfinity;
  }
  const WhittedTracer tracer(scene, optical_properties(scene), glm::vec3(0.f, 5.f, 5.f), refraction_only(3));
  auto truth = make_reference_caster("truth");
  truth->build(scene);
  RayTreeResults res;
  const RayTree tree = trace_ray_tree(*truth, tracer, rays, &res);
  // Bounce 0 starts at the front face (inside), bounce 1 at the back face (out), bounce 2 would
  // start wherever the outgoing ray hits (nothing).
  const RayTreeSet& inside = set_of(tree, RayType::refraction, 0);
  const RayTreeSet& out = set_of(tree, RayType::refraction, 1);
  const RayTreeSet& after = set_of(tree, RayType::refraction, 2);
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double a = angles[i];
    const glm::vec3 d = rays.rays[i].dir;
    ASSERT_TRUE(inside.rays.rays[i].active()) << a;
    // Inside: bent towards the normal, and the next hit is the back face, not the front again.
    const double t_in = std::asin(std::sin(a) / 1.5);
    EXPECT_NEAR(inside.rays.rays[i].dir.x, std::sin(t_in), 1e-5) << a;
    const Hit& back = res.hits[*tree.find(RayType::refraction, 0)][i];
    ASSERT_TRUE(back.hit());
    EXPECT_LT(scene.geometric_normal(back.prim).z, 0.f) << "the back face (z = -0.1), a = " << a;
    // Out: the entry direction again, shifted sideways by 0.2 tan(t_in), origin just behind the slab.
    ASSERT_TRUE(out.rays.rays[i].active()) << a;
    const Ray& r = out.rays.rays[i];
    EXPECT_NEAR(glm::length(r.dir - d), 0.f, 2e-6f) << a;
    // The inside ray starts eps inside the front face (the offset rule), so it crosses 0.2 - eps.
    const double entry_x = std::tan(a) * 0.9;  // where the ray met z = 0.1
    const float diag = scene.bounds().diagonal();
    const double eps_in = offset_epsilon(glm::vec3(float(entry_x), 0.3f, 0.1f), diag);
    const float eps_out = offset_epsilon(r.org, diag);
    EXPECT_NEAR(r.org.x, entry_x + (0.2 - eps_in) * std::tan(t_in), 2e-5) << a;
    EXPECT_NEAR(r.org.y, 0.3f, 1e-5f);
    EXPECT_NEAR(r.org.z, -0.1f - eps_out, 1e-6f) << "just behind the back face";
    EXPECT_FALSE(res.hits[*tree.find(RayType::refraction, 1)][i].hit()) << "leaves the slab for good";
    // Throughput: (1 - R) at each face, the same R both ways.
    const float r_in = fresnel_dielectric(float(std::cos(a)), 1.f, 1.5f);
    EXPECT_NEAR(out.weight[i].x, (1.f - r_in) * (1.f - r_in), 1e-4f) << a;
    EXPECT_FALSE(after.rays.rays[i].active());  // nothing left to refract
  }
}

// A ray through a glass sphere exits on the far side, deviated by 2 (i - t) towards the axis.
TEST(WhittedGlass, RayThroughASphereExitsOnTheFarSide) {
  Scene scene = make_uv_sphere(192, 96, glm::vec3(0.f), 1.f);
  scene.materials.assign(1, glass_material(1.5f));
  const std::vector<double> offsets = {0.0, 0.2, 0.5, 0.8, 0.95};
  RayImage rays(int(offsets.size()), 1);
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    rays.rays[i].org = glm::vec3(float(offsets[i]), 0.f, 5.f);
    rays.rays[i].dir = glm::vec3(0.f, 0.f, -1.f);
    rays.rays[i].tnear = 0.f;
    rays.rays[i].tfar = kInfinity;
  }
  const WhittedTracer tracer(scene, optical_properties(scene), glm::vec3(0.f, 5.f, 5.f), refraction_only(2));
  auto truth = make_reference_caster("truth");
  truth->build(scene);
  RayTreeResults res;
  const RayTree tree = trace_ray_tree(*truth, tracer, rays, &res);
  const RayTreeSet& out = set_of(tree, RayType::refraction, 1);
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const double b = offsets[i];
    const double ti = std::asin(b), tt = std::asin(b / 1.5);
    const double dev = 2.0 * (ti - tt);
    // Exit point: the entry point (b, 0, sqrt(1 - b^2)) rotated by pi - 2 tt about the y axis
    // (towards -z), where the inside chord meets the sphere again.
    const double entry_angle = std::atan2(b, std::sqrt(1.0 - b * b));  // from +z towards +x
    const double exit_angle = entry_angle + std::numbers::pi - 2.0 * tt;
    const glm::dvec3 exit(std::sin(exit_angle), 0.0, std::cos(exit_angle));
    ASSERT_TRUE(out.rays.rays[i].active()) << b;
    const Ray& r = out.rays.rays[i];
    EXPECT_LT(r.org.z, 0.f) << "on the far side, b = " << b;
    EXPECT_NEAR(glm::distance(glm::dvec3(r.org), exit), 0.0, 3e-3) << b;
    EXPECT_NEAR(r.dir.x, -std::sin(dev), 3e-3) << b;
    EXPECT_NEAR(r.dir.z, -std::cos(dev), 3e-3) << b;
    EXPECT_GT(glm::dot(glm::dvec3(r.dir), exit), 0.0) << "pointing out of the sphere, b = " << b;
    EXPECT_FALSE(res.hits[*tree.find(RayType::refraction, 1)][i].hit()) << "it does not re-enter, b = " << b;
  }
}

// With index 1 nothing bends: the ray through the sphere keeps its line.
TEST(WhittedGlass, IndexOneSphereLeavesRaysUnbent) {
  Scene scene = make_uv_sphere(64, 32, glm::vec3(0.f), 1.f);
  scene.materials.assign(1, glass_material(1.f));
  RayImage rays(3, 1);
  for (int i = 0; i < 3; ++i) {
    rays.rays[std::size_t(i)].org = glm::vec3(0.3f * float(i), 0.1f, 5.f);
    rays.rays[std::size_t(i)].dir = glm::normalize(glm::vec3(0.01f, 0.f, -1.f));
    rays.rays[std::size_t(i)].tnear = 0.f;
    rays.rays[std::size_t(i)].tfar = kInfinity;
  }
  const WhittedTracer tracer(scene, optical_properties(scene), glm::vec3(0.f, 5.f, 5.f), refraction_only(2));
  auto truth = make_reference_caster("truth");
  truth->build(scene);
  const RayTree tree = trace_ray_tree(*truth, tracer, rays);
  const RayTreeSet& out = set_of(tree, RayType::refraction, 1);
  EXPECT_TRUE(tree.find(RayType::reflection, 0) == std::nullopt);
  for (int i = 0; i < 3; ++i) {
    const Ray& r = out.rays.rays[std::size_t(i)];
    ASSERT_TRUE(r.active());
    EXPECT_EQ(r.dir, rays.rays[std::size_t(i)].dir);
    // On the original line: org - org0 parallel to dir.
    const glm::vec3 w = r.org - rays.rays[std::size_t(i)].org;
    EXPECT_NEAR(glm::length(glm::cross(w, r.dir)), 0.f, 1e-4f);
  }
}

}  // namespace
}  // namespace oqbench
