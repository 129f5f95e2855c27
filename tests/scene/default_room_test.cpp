// The embedded default scene: the object's triangle budget, a closed room, the materials the
// ray types need, a light inside, and a camera that sees every object.
#include "renderer/scene/default_room.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/scene/torus_knot.hpp"
#include "scene/scene_checks.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <set>

namespace oqbench {
namespace {

// The walls are the first 12 triangles (6 quads).
constexpr std::size_t kWallTriangles = 12;

TEST(DefaultRoom, ObjectTriangleCountFollowsTheParameter) {
  for (std::size_t n : {2000u, 10000u, 100000u, 333333u}) {
    const Scene s = make_default_room({n});
    const auto [first, last] = test::material_range(s, test::material_id(s, "knot"));
    const double got = double(last - first);
    EXPECT_NEAR(got, double(n), 0.01 * double(n)) << n;
    // Everything but the knot is fixed (walls, mirror block, sphere): under 10k triangles.
    EXPECT_LT(s.triangle_count() - (last - first), 10000u);
  }
  EXPECT_GE(make_default_room({18}).triangle_count(), 18u);
  EXPECT_THROW(make_default_room({17}), InputError);
  try {
    make_default_room({0});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object_triangles"), std::string::npos) << e.what();
  }
}

TEST(DefaultRoom, IsClosedWithMaterialsNormalsAndLight) {
  const Scene s = make_default_room({5000});
  ASSERT_TRUE(test::well_formed(s));
  EXPECT_EQ(s.name, "default-room");
  EXPECT_EQ(s.source, "builtin:default-room");
  EXPECT_LT(test::max_normal_error(s), 1e-5f);
  EXPECT_EQ(s.stats().degenerate_triangles, 0u);
  // Walls: closed, facing in; the sphere and the knot are closed surfaces too.
  EXPECT_EQ(test::open_edges(s, 0, kWallTriangles), 0u);
  const Bounds room = s.bounds();
  EXPECT_NEAR(room.extent().x, 10.f, 1e-5f);
  EXPECT_NEAR(room.extent().z, 10.f, 1e-5f);
  for (std::size_t t = 0; t < kWallTriangles; ++t) {
    const glm::vec3 centroid = (s.corner(t, 0) + s.corner(t, 1) + s.corner(t, 2)) / 3.f;
    EXPECT_GT(glm::dot(s.normals[3 * t], room.center() - centroid), 0.f) << t;
  }
  for (const char* name : {"glass", "knot"}) {
    const auto [first, last] = test::material_range(s, test::material_id(s, name));
    EXPECT_GT(last, first) << name;
    EXPECT_EQ(test::open_edges(s, first, last), 0u) << name;
    for (std::size_t t = first; t < last; ++t)
      ASSERT_GT(glm::dot(s.geometric_normal(t), s.normals[3 * t] + s.normals[3 * t + 1] + s.normals[3 * t + 2]), 0.f)
          << name << " triangle " << t << " is wound against its normals";
  }
  // Material set-up the secondary ray types rely on.
  const Material& mirror = s.materials.at(test::material_id(s, "mirror"));
  EXPECT_EQ(mirror.ks, glm::vec3(0.9f));
  EXPECT_EQ(mirror.illum, 3);
  const Material& glass = s.materials.at(test::material_id(s, "glass"));
  EXPECT_FLOAT_EQ(glass.d, 0.1f);
  EXPECT_EQ(glass.tf, glm::vec3(0.9f));
  EXPECT_FLOAT_EQ(glass.ni, 1.5f);
  EXPECT_EQ(glass.illum, 7);
  // Distinct wall colours.
  std::set<std::tuple<float, float, float>> colours;
  for (std::size_t t = 0; t < kWallTriangles; ++t) {
    const glm::vec3 kd = s.materials[s.material_ids[t]].kd;
    colours.insert({kd.x, kd.y, kd.z});
  }
  EXPECT_EQ(colours.size(), 6u);
  // The light is inside the room, above every object, and sees the floor's centre.
  const glm::vec3 light = default_room_light();
  EXPECT_TRUE(room.contains(light));
  Bounds objects;
  for (std::size_t i = 3 * kWallTriangles; i < s.positions.size(); ++i) objects.grow(s.positions[i]);
  EXPECT_GT(light.y, objects.hi.y);
  EXPECT_LT(light.y, room.hi.y);
}

TEST(DefaultRoom, KnotTubeNeverMeetsItself) {
  // Every tube vertex keeps (at least) the tube radius from the whole centre line: were the tube
  // to pass through itself, some vertex would come closer to another part of the line.
  const TorusKnot knot;
  Scene s;
  s.materials.push_back(Material{});
  add_torus_knot(s, knot, {240, 12}, glm::vec3(0.f), 1.f, 0);
  std::vector<glm::dvec3> line(3000);
  for (std::size_t i = 0; i < line.size(); ++i)
    line[i] = torus_knot_point(knot, 2.0 * std::numbers::pi * double(i) / double(line.size()));
  double closest = 1e30;
  for (std::size_t v = 0; v < s.positions.size(); v += 7)
    for (const glm::dvec3& c : line) closest = std::min(closest, glm::length(glm::dvec3(s.positions[v]) - c));
  EXPECT_GT(closest, 0.98 * knot.tube_radius);
}

TEST(DefaultRoom, CameraSeesEveryObjectAndNoRayEscapes) {
  const Scene s = make_default_room({2000});
  const CameraPose pose = default_room_camera();
  EXPECT_TRUE(s.bounds().contains(pose.position));
  const PinholeCamera cam(pose, 48, 36);
  std::set<std::string> seen;
  for (int y = 0; y < cam.height(); ++y)
    for (int x = 0; x < cam.width(); ++x) {
      const Hit h = test::brute_force_closest(s, cam.origin(), cam.direction(x, y));
      ASSERT_TRUE(h.hit()) << "pixel " << x << "," << y << " escapes the room";
      // Seen from inside, walls are hit on their front side.
      if (h.prim < kWallTriangles) {
        ASSERT_LT(glm::dot(s.normals[3 * h.prim], cam.direction(x, y)), 0.f);
      }
      seen.insert(s.materials[s.material_ids[h.prim]].name);
    }
  for (const char* name : {"mirror", "glass", "knot", "floor", "wall-back"})
    EXPECT_TRUE(seen.count(name)) << name << " is not in view";
}

}  // namespace
}  // namespace oqbench
