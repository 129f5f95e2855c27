// Secondary rays through the OQ method's pairing (trace_closest with a selected ray set) against the
// double-precision ground truth: reflection and random rays from hit points, grazing and
// axis-parallel rays, and refraction rays that start inside a closed glass object and must leave
// through its far side.
#include "oq_test_support.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "secondary_ray_builders.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace oqbench::oq {
namespace {

using test::closest;

constexpr std::uint32_t kRoomTriangles = 24;  // make_box_room: 12 wall triangles, then the box's 12
const glm::vec3 kBoxLo = glm::vec3(-0.2f, -0.3f, -0.1f) * 4.f, kBoxHi = glm::vec3(0.1f, -0.1f, 0.25f) * 4.f;
const glm::vec3 kSphereCentre(0.7f, 0.6f, -0.9f);
constexpr float kSphereRadius = 0.7f;

Scene room_with_sphere() {
  return test::merged(make_box_room(4.f), make_uv_sphere(32, 16, kSphereCentre, kSphereRadius));
}

PinholeCamera camera_towards(const glm::vec3& at, int w, int h, float fov = 60.f) {
  CameraPose pose;
  pose.position = {0.3f, 0.2f, 1.5f};
  pose.forward = at - pose.position;
  pose.fov_y_deg = fov;
  return PinholeCamera(pose, w, h);
}

// Casts `rays` as set (type, bounce) with `oq` over two frames, checks both against truth
// (>= 99.95% of the active rays, same-distance ties counted) and returns the last hits.
std::vector<Hit> expect_agreement(OqMethod& oq, RayCaster& truth, const RayImage& rays, const char* type, int bounce,
                                  double required = 0.9995) {  // measured: 1.0
  const std::vector<Hit> expected = closest(truth, rays);
  std::vector<Hit> got(rays.rays.size());
  for (int f = 0; f < 2; ++f) {
    FrameStats s;
    oq.trace_closest(RaySet{*ray_type_from_name(type), bounce}, rays, got, s);
    EXPECT_GE(test::active_hit_agreement(rays, got, expected), required) << type << " " << bounce << " frame " << f;
  }
  return got;
}

TEST(OqSecondaryRays, ReflectionAndRandomRaysFromHitPointsAgreeWithTruth) {
  const Scene scene = room_with_sphere();
  auto truth = test::truth_for(scene);
  const PinholeCamera cam = camera_towards(kSphereCentre, 64, 48, 75.f);
  const RayImage primary = test::camera_rays(cam);
  const std::vector<Hit> h0 = test::primary_hits(*truth, cam);
  RayImage mirror = test::reflected(scene, primary, h0);
  const RayImage random = test::scattered(scene, primary, h0, 17);
  ASSERT_GT(mirror.active_count(), primary.rays.size() * 9 / 10);
  for (auto split : {SplitCriterion::RelativeArea, SplitCriterion::FirstSph}) {
    SCOPED_TRACE(split_criterion_name(split));
    OqParams p = test::small_params();
    p.pairing.split = split;
    OqMethod oq(p);
    oq.build(scene);
    const std::vector<Hit> h1 = expect_agreement(oq, *truth, mirror, "reflection", 0);
    expect_agreement(oq, *truth, random, "refraction", 0);
    // The next bounce from oq's own hits (as a Whitted tracer running on oq would).
    const RayImage mirror1 = test::reflected(scene, mirror, h1);
    ASSERT_GT(mirror1.active_count(), mirror.active_count() / 2);
    expect_agreement(oq, *truth, mirror1, "reflection", 1);
    expect_agreement(oq, *truth, test::scattered(scene, mirror, h1, 3), "refraction", 1);
  }
  // Directions of any length: t is in units of the direction.
  for (Ray& r : mirror.rays) r.dir *= 3.7f;
  OqMethod oq(test::small_params());
  oq.build(scene);
  expect_agreement(oq, *truth, mirror, "reflection", 0);
}

TEST(OqSecondaryRays, GrazingAndAxisParallelRaysFromSurfaces) {
  const Scene scene = make_box_room(4.f);
  auto truth = test::truth_for(scene);
  const float diag = scene.bounds().diagonal();
  const float eps = offset_epsilon(glm::vec3(2.f), diag);
  // Directions with exact zeros (and negative zeros), diagonals in a plane, and grazing ones.
  const std::vector<glm::vec3> dirs = {{1, 0, 0},         {-1, 0, 0},        {0, 0, 1},        {0, 0, -1},
                                       {-0.f, 0, 1},      {1, 0, 1},         {1, -0.f, -1},    {0, 1, 0},
                                       {1, 1e-4f, 0},     {1, -1e-5f, 0.3f}, {0, 1e-6f, -1},   {-1, 2e-3f, -1},
                                       {0.3f, -1e-3f, 1}, {1e-7f, 1, 0},     {0.5f, 1e-4f, -1}};
  const int w = int(dirs.size()), h = 36;
  RayImage rays(w, h);
  for (int y = 0; y < h; ++y) {
    // Origins just above the floor, just off a wall, on the room's centre lines and on the box top.
    const float s = -1.9f + 3.8f * float(y % 12) / 11.f;
    glm::vec3 org;
    if (y < 12)
      org = {s, -2.f + eps, 0.37f * s};
    else if (y < 24)
      org = {-2.f + eps, 0.29f * s, s};
    else
      org = {glm::mix(kBoxLo.x, kBoxHi.x, float(y - 24) / 11.f), kBoxHi.y + eps, 0.5f * (kBoxLo.z + kBoxHi.z)};
    for (int x = 0; x < w; ++x) {
      Ray r;
      r.org = org;
      r.dir = dirs[std::size_t(x)];
      rays.rays[std::size_t(y) * std::size_t(w) + std::size_t(x)] = r;
    }
  }
  // Rays leaving the surfaces into the room: every one hits a wall or the box.
  OqMethod oq(test::small_params());
  oq.build(scene);
  std::size_t missing = 0;
  const std::vector<Hit> got = expect_agreement(oq, *truth, rays, "reflection", 0, 1.0);
  for (std::size_t i = 0; i < got.size(); ++i)
    if (rays.rays[i].dir.y >= 0.f || i / std::size_t(w) >= 12) missing += !got[i].hit();
  EXPECT_EQ(missing, 0u);
  // The same rays from the centre of the room: exact hits on wall diagonals and box edges.
  for (Ray& r : rays.rays) r.org = glm::vec3(0.f, 0.3f, 0.f);
  expect_agreement(oq, *truth, rays, "reflection", 1, 1.0);
}

// Refraction into a closed object at every hit of `in` on its triangles [first, last): Snell's
// law with index `ior` about the geometric normal (outward: away from `centre`), origin offset to
// the inside. Leaving (`inside` = true): from inside hits, refracted out (offset outside), or
// reflected back in under total internal reflection (offset inside; `tir` marks those rays).
RayImage refracted(const Scene& scene, const RayImage& in, std::span<const Hit> hits, std::uint32_t first,
                   std::uint32_t last, const glm::vec3& centre, float ior, bool inside, std::vector<bool>* tir) {
  RayImage out(in.width, in.height);
  const float diag = scene.bounds().diagonal();
  if (tir) tir->assign(out.rays.size(), false);
  for (std::size_t i = 0; i < out.rays.size(); ++i) {
    const Hit& h = hits[i];
    if (!in.rays[i].active() || !h.hit() || h.prim < first || h.prim >= last) continue;
    const glm::vec3 p = hit_position(scene, h);
    glm::vec3 outward = glm::normalize(scene.geometric_normal(h.prim));
    if (glm::dot(outward, p - centre) < 0.f) outward = -outward;
    const glm::vec3 d = glm::normalize(in.rays[i].dir);
    const glm::vec3 facing = inside ? -outward : outward;  // against the incident direction
    if (!(glm::dot(d, facing) < 0.f)) continue;
    Ray r;
    const glm::vec3 t = glm::refract(d, facing, inside ? ior : 1.f / ior);
    if (t == glm::vec3(0.f)) {  // total internal reflection: stays inside
      r.dir = glm::reflect(d, facing);
      r.org = offset_origin(p, -outward, diag);
      if (tir) (*tir)[i] = true;
    } else {
      r.dir = t;
      r.org = offset_origin(p, inside ? outward : -outward, diag);
    }
    out.rays[i] = r;
  }
  return out;
}

// Enters the object [first, last) from the camera, checks that every ray inside hits the object's
// far side (never the surface it entered by), then leaves and checks that no leaving ray hits the
// (convex) object again while every reflected one does.
void expect_glass_passage(const Scene& scene, const PinholeCamera& cam, std::uint32_t first, std::uint32_t last,
                          const glm::vec3& centre, float ior) {
  auto truth = test::truth_for(scene);
  const RayImage primary = test::camera_rays(cam);
  const std::vector<Hit> h0 = test::primary_hits(*truth, cam);
  const RayImage in = refracted(scene, primary, h0, first, last, centre, ior, false, nullptr);
  ASSERT_GT(in.active_count(), 200u) << "the view should see the object";
  OqMethod oq(test::small_params());
  oq.build(scene);
  const std::vector<Hit> h1 = expect_agreement(oq, *truth, in, "refraction", 0);
  for (std::size_t i = 0; i < h1.size(); ++i) {
    if (!in.rays[i].active()) continue;
    ASSERT_TRUE(h1[i].hit()) << "a ray inside a closed object left it at " << i;
    EXPECT_GE(h1[i].prim, first) << i;
    EXPECT_LT(h1[i].prim, last) << i;
    EXPECT_NE(h1[i].prim, h0[i].prim) << "re-hit the entry triangle at " << i;
    const glm::vec3 q = hit_position(scene, h1[i]);
    EXPECT_GT(glm::dot(q - hit_position(scene, h0[i]), in.rays[i].dir), 0.f) << i;
  }
  std::vector<bool> tir;
  const RayImage out = refracted(scene, in, h1, first, last, centre, ior, true, &tir);
  ASSERT_GT(out.active_count(), in.active_count() * 9 / 10);
  const std::vector<Hit> h2 = expect_agreement(oq, *truth, out, "refraction", 1);
  std::size_t leaving = 0, reflected = 0;
  for (std::size_t i = 0; i < h2.size(); ++i) {
    if (!out.rays[i].active()) continue;
    ASSERT_TRUE(h2[i].hit()) << "the room is closed: every ray hits something, " << i;
    const bool on_object = h2[i].prim >= first && h2[i].prim < last;
    EXPECT_EQ(on_object, bool(tir[i])) << (tir[i] ? "a reflected ray left" : "a leaving ray re-hit the object")
                                       << " at " << i;
    (tir[i] ? reflected : leaving) += 1;
  }
  EXPECT_GT(leaving, 100u);
}

TEST(OqSecondaryRays, RefractionIntoAGlassSphereLeavesThroughTheFarSide) {
  const Scene scene = room_with_sphere();
  expect_glass_passage(scene, camera_towards(kSphereCentre, 48, 40, 45.f), kRoomTriangles,
                       std::uint32_t(scene.triangle_count()), kSphereCentre, 1.5f);
}

TEST(OqSecondaryRays, RefractionThroughAGlassSlab) {
  const Scene scene = make_box_room(4.f);
  const glm::vec3 centre = 0.5f * (kBoxLo + kBoxHi);
  expect_glass_passage(scene, camera_towards(centre, 48, 40, 50.f), 12, kRoomTriangles, centre, 1.5f);
}

}  // namespace
}  // namespace oqbench::oq
