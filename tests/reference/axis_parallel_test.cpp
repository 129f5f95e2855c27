// Axis-parallel rays in the box room: direction components exactly zero (and -0), origins on the
// floating box's face planes and edge lines, so that rays run inside face planes and meet edges
// and vertices exactly. Every method must find the analytically nearest surface.
#include "reference_test_support.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace oqbench {
namespace {

constexpr float kSize = 4.f;  // the room is [-2, 2]^3

// The floating box of make_box_room (its last 12 triangles).
Bounds floating_box(const Scene& room) {
  Bounds b;
  for (std::size_t t = room.triangle_count() - 12; t < room.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) b.grow(room.corner(t, k));
  return b;
}

// Distance along an axis-parallel unit ray to the nearest surface: the closed floating box when the
// ray's other two coordinates lie within it (faces, edges and corners included), else the wall.
float expected_t(const Ray& r, const Bounds& box, bool& hits_box) {
  const int a = r.dir.x != 0.f ? 0 : (r.dir.y != 0.f ? 1 : 2);
  const float s = r.dir[a];
  const float wall = s > 0.f ? 0.5f * kSize - r.org[a] : r.org[a] + 0.5f * kSize;
  bool inside = true;
  for (int k = 0; k < 3; ++k)
    if (k != a) inside = inside && r.org[k] >= box.lo[k] && r.org[k] <= box.hi[k];
  const float face = s > 0.f ? box.lo[a] - r.org[a] : r.org[a] - box.hi[a];
  hits_box = inside && face > 0.f;
  return hits_box ? face : wall;
}

RayImage axis_rays(const Bounds& box, std::vector<bool>& box_expected, std::vector<float>& t_expected) {
  // Coordinates: the box's planes, points inside and outside it; origins outside the box.
  std::vector<Ray> rays;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.f, -1.f}) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      const float vb[] = {box.lo[b], box.hi[b], 0.5f * (box.lo[b] + box.hi[b]), box.lo[b] - 0.05f, box.hi[b] + 0.3f};
      const float vc[] = {box.lo[c], box.hi[c], 0.3f * box.lo[c] + 0.7f * box.hi[c], box.hi[c] + 0.01f};
      for (float yb : vb)
        for (float yc : vc) {
          Ray r;
          r.org[a] = s > 0.f ? -1.9f : 1.9f;  // outside the box along the axis, inside the room
          r.org[b] = yb;
          r.org[c] = yc;
          r.dir = glm::vec3(0.f);
          r.dir[a] = s;
          r.dir[b] = (rays.size() % 2) ? -0.f : 0.f;  // negative zero as well
          r.tnear = 0.f;
          r.tfar = kInfinity;
          rays.push_back(r);
        }
    }
  // And from the room's centre: straight through the walls' diagonals.
  for (int a = 0; a < 3; ++a)
    for (float s : {1.f, -1.f}) {
      Ray r{glm::vec3(0.f), 0.f, glm::vec3(0.f), kInfinity};
      r.dir[a] = s;
      rays.push_back(r);
    }
  RayImage img(int(rays.size()), 1);
  img.rays = rays;
  box_expected.clear();
  t_expected.clear();
  for (const Ray& r : rays) {
    bool hb = false;
    t_expected.push_back(expected_t(r, box, hb));
    box_expected.push_back(hb);
  }
  return img;
}

TEST(AxisParallel, EveryMethodFindsTheNearestSurface) {
  for (float scale : {1.f, 1e6f, 1e-4f}) {
    const Scene room = transformed(make_box_room(kSize), 1.f, glm::vec3(0.f));
    const Bounds box = floating_box(room);
    std::vector<bool> box_expected;
    std::vector<float> t_expected;
    RayImage rays = axis_rays(box, box_expected, t_expected);
    // Scale scene and rays together (exact for powers of two only, so compare relatively).
    const Scene scene = transformed(room, scale, glm::vec3(0.f));
    for (Ray& r : rays.rays) r.org *= scale;
    std::size_t hits_box = 0;
    for (bool b : box_expected) hits_box += b ? 1 : 0;
    ASSERT_GT(hits_box, 20u);
    for (const std::string& name : reference_caster_names()) {
      SCOPED_TRACE(name + " scale " + std::to_string(scale));
      const auto caster = test::built(name, scene);
      const auto hits = test::trace_closest(*caster, rays);
      const auto occ = test::trace_occluded(*caster, rays);
      for (std::size_t i = 0; i < hits.size(); ++i) {
        const Ray& r = rays.rays[i];
        ASSERT_TRUE(hits[i].hit()) << "ray " << i << " org " << r.org.x << "," << r.org.y << "," << r.org.z;
        EXPECT_NEAR(hits[i].t, scale * t_expected[i], 2e-6f * scale * t_expected[i])
            << "ray " << i << " org " << r.org.x << "," << r.org.y << "," << r.org.z << " dir " << r.dir.x << ","
            << r.dir.y << "," << r.dir.z;
        EXPECT_EQ(hits[i].prim >= room.triangle_count() - 12, bool(box_expected[i])) << "ray " << i;
        EXPECT_EQ(occ[i], 1) << "ray " << i;
      }
    }
  }
}

}  // namespace
}  // namespace oqbench
