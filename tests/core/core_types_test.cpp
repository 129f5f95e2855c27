// The shared value types of renderer/core: rays and hits, bounds, the pinhole camera (the one ray
// formula every method uses, and the rasterization matrices that must match it) and the secondary
// ray rule every method casts.
#include "renderer/core/bounds.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/core/secondary_rays.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace oqbench {
namespace {

TEST(Ray, ActiveAndInactive) {
  Ray r;
  EXPECT_TRUE(r.active());  // tnear 0, tfar +inf
  r.tfar = 0.f;
  EXPECT_TRUE(r.active());  // a zero-length interval is still a ray
  EXPECT_FALSE(Ray::inactive().active());
  EXPECT_FALSE(Hit{}.hit());
  EXPECT_TRUE((Hit{1.f, 3, 0.f, 0.f}).hit());
}

TEST(Bounds, GrowAreaContainsAxis) {
  Bounds b;
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.area(), 0.f);
  EXPECT_EQ(b.diagonal(), 0.f);
  EXPECT_TRUE(b.contains(Bounds{}));  // the empty box is in every box
  b.grow(glm::vec3(1.f, 2.f, 3.f));
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.area(), 0.f);  // a point
  b.grow(glm::vec3(-1.f, 0.f, 3.5f));
  EXPECT_EQ(b.lo, glm::vec3(-1.f, 0.f, 3.f));
  EXPECT_EQ(b.hi, glm::vec3(1.f, 2.f, 3.5f));
  EXPECT_FLOAT_EQ(b.area(), 2.f * (2.f * 2.f + 2.f * 0.5f + 0.5f * 2.f));
  EXPECT_FLOAT_EQ(b.diagonal(), std::sqrt(4.f + 4.f + 0.25f));
  EXPECT_EQ(b.center(), glm::vec3(0.f, 1.f, 3.25f));
  EXPECT_TRUE(b.contains(glm::vec3(1.f, 2.f, 3.5f)));  // closed
  EXPECT_FALSE(b.contains(glm::vec3(1.f, 2.f, 3.51f)));
  EXPECT_EQ(b.largest_axis(), 0);  // x and y tie at 2: x
  Bounds c;
  c.grow(glm::vec3(0.f));
  c.grow(glm::vec3(0.f, 0.f, 9.f));
  EXPECT_EQ(c.largest_axis(), 2);
  c.grow(b);
  EXPECT_TRUE(c.contains(b));
}

CameraPose looking(glm::vec3 from, glm::vec3 forward, float fov = 60.f) {
  CameraPose p;
  p.position = from;
  p.forward = forward;
  p.fov_y_deg = fov;
  p.near = 0.1f;
  p.far = 100.f;
  return p;
}

TEST(PinholeCamera, PixelDirectionsFollowTheFieldOfView) {
  const PinholeCamera cam(looking({1.f, 2.f, 3.f}, {0.f, 0.f, -2.f}, 90.f), 4, 2);
  EXPECT_EQ(cam.forward(), glm::vec3(0.f, 0.f, -1.f));
  // Pixel steps: 2 tan(fov/2) / height per pixel, to the right and upwards, square pixels.
  EXPECT_NEAR(glm::length(cam.dv()), 2.f * std::tan(glm::radians(45.f)) / 2.f, 1e-6f);
  EXPECT_NEAR(glm::length(cam.du()), glm::length(cam.dv()), 1e-6f);
  EXPECT_NEAR(glm::dot(cam.du(), cam.dv()), 0.f, 1e-7f);
  EXPECT_GT(cam.du().x, 0.f);
  EXPECT_GT(cam.dv().y, 0.f);
  // Pixel (0, 0) is the top-left one: left and up of the centre, half a pixel in.
  const glm::vec3 d = cam.direction(0, 0);
  EXPECT_NEAR(glm::length(d), 1.f, 1e-6f);
  const glm::vec3 expect = glm::normalize(glm::vec3(-1.5f * 1.f, 0.5f * 1.f, -1.f));
  EXPECT_NEAR(glm::length(d - expect), 0.f, 1e-6f);
  // Double precision agrees with single.
  EXPECT_NEAR(glm::length(glm::dvec3(d) - cam.direction_d(0, 0)), 0.0, 1e-6);
}

TEST(PinholeCamera, RasterizationMatricesMatchTheRays) {
  // A point along pixel (x, y)'s ray projects onto that pixel's centre (y = 0 the top row; the
  // rasterization passes flip y so that framebuffer row y is image row y).
  const int w = 64, h = 48;
  const PinholeCamera cam(looking({0.3f, 1.2f, 2.2f}, glm::vec3(-0.3f, -1.2f, -2.2f), 55.f), w, h);
  const glm::mat4 vp = cam.projection() * cam.view();
  for (auto [x, y] : {std::pair{0, 0}, std::pair{63, 0}, std::pair{17, 29}, std::pair{63, 47}}) {
    const glm::vec4 c = vp * glm::vec4(cam.origin() + 5.f * cam.direction(x, y), 1.f);
    const float px = (c.x / c.w * 0.5f + 0.5f) * float(w);
    const float py = (0.5f - c.y / c.w * 0.5f) * float(h);
    EXPECT_NEAR(px, float(x) + 0.5f, 1e-3f) << x << "," << y;
    EXPECT_NEAR(py, float(y) + 0.5f, 1e-3f) << x << "," << y;
    EXPECT_GT(c.z / c.w, -1.f);
    EXPECT_LT(c.z / c.w, 1.f);
  }
}

// One triangle facing +z at z = 0, and a hit on it.
Scene one_triangle() {
  Scene s;
  s.positions = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}};
  s.normals = {{0.f, 0.f, 1.f}, {0.f, 0.f, 1.f}, {0.f, 0.f, 1.f}};
  s.material_ids = {0};
  s.materials.push_back(Material{});
  return s;
}

TEST(SecondaryRays, OffsetRuleIsScaleAwareAndNeverBelowTheFloatSpacing) {
  const glm::vec3 p(1000.f, 0.f, 0.f);
  const float eps_small = offset_epsilon(p, 1e-6f);  // a tiny scene far from the origin
  EXPECT_GE(eps_small, 64.f * (std::nextafter(1000.f, 2000.f) - 1000.f));
  EXPECT_FLOAT_EQ(offset_epsilon(glm::vec3(0.f), 1000.f), 1e-5f * 1000.f);  // 64 ulp(0) is denormal-small
  EXPECT_GT(offset_epsilon(p, 2000.f), offset_epsilon(p, 1000.f));
  EXPECT_EQ(offset_origin(glm::vec3(0.f), glm::vec3(0.f, 0.f, 1.f), 1000.f), glm::vec3(0.f, 0.f, 0.01f));
}

TEST(SecondaryRays, ShadowRayRule) {
  const Scene s = one_triangle();
  const float diag = 1.f;
  const Hit h{1.f, 0, 0.25f, 0.25f};
  EXPECT_EQ(hit_position(s, h), glm::vec3(0.25f, 0.25f, 0.f));
  const glm::vec3 light(0.25f, 0.25f, 5.f);
  // Seen from +z: offset to +z, towards the light, stopping short of it.
  const Ray r = shadow_ray(s, h, glm::vec3(0.f, 0.f, 3.f), light, diag);
  ASSERT_TRUE(r.active());
  EXPECT_GT(r.org.z, 0.f);
  EXPECT_FLOAT_EQ(r.org.z, offset_epsilon(glm::vec3(0.25f, 0.25f, 0.f), diag));
  EXPECT_EQ(r.org + r.dir, light);
  EXPECT_EQ(r.tnear, 0.f);
  EXPECT_FLOAT_EQ(r.tfar, 1.f - 1e-4f);
  // Seen from -z the light is on the far side: unlit, no ray.
  EXPECT_FALSE(shadow_ray(s, h, glm::vec3(0.f, 0.f, -3.f), light, diag).active());
  // From -z with the light below too: offset to -z (the viewer's side), whatever the winding.
  const Ray under = shadow_ray(s, h, glm::vec3(0.f, 0.f, -3.f), glm::vec3(0.25f, 0.25f, -5.f), diag);
  ASSERT_TRUE(under.active());
  EXPECT_LT(under.org.z, 0.f);
  // A miss and a degenerate triangle get none.
  EXPECT_FALSE(shadow_ray(s, Hit{}, glm::vec3(0.f, 0.f, 3.f), light, diag).active());
  Scene flat = s;
  flat.positions[2] = glm::vec3(2.f, 0.f, 0.f);  // collinear corners
  EXPECT_FALSE(shadow_ray(flat, h, glm::vec3(0.f, 0.f, 3.f), light, diag).active());
  // make_shadow_rays applies the rule per pixel.
  const std::vector<Hit> hits{h, Hit{}};
  const RayImage img = make_shadow_rays(s, hits, 2, 1, glm::vec3(0.f, 0.f, 3.f), light);
  EXPECT_TRUE(img.rays[0].active());
  EXPECT_FALSE(img.rays[1].active());
}

}  // namespace
}  // namespace oqbench
