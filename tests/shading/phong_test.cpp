// The surface point of a hit: normals facing the viewer, degenerate triangles.
#include "renderer/shading/phong.hpp"

#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(Phong, NormalsFaceTheViewer) {
  DefaultRoomParams p;
  p.object_triangles = 100;
  const Scene scene = make_default_room(p);
  Hit h;
  h.prim = 0;  // the floor (normal +y)
  h.u = h.v = 0.25f;
  const SurfacePoint above = surface_point(scene, h, glm::vec3(0.f, 3.f, 0.f));
  const SurfacePoint below = surface_point(scene, h, glm::vec3(0.f, -3.f, 0.f));
  EXPECT_GT(above.ng.y, 0.99f);
  EXPECT_GT(above.n.y, 0.99f);
  EXPECT_LT(below.ng.y, -0.99f);
  EXPECT_LT(below.n.y, -0.99f);
  EXPECT_EQ(above.outward, below.outward);  // the winding normal does not depend on the viewer
  EXPECT_FALSE(above.degenerate);
}

}  // namespace
}  // namespace oqbench
