#include "renderer/camera/frame_mapping.hpp"
#include "renderer/core/errors.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(FrameMapping, ZUpToYUpIsARotation) {
  const FrameMapping m = FrameMapping::z_up_to_y_up();
  EXPECT_EQ(m.direction({0, 0, 1}), glm::vec3(0, 1, 0));   // their up is our up
  EXPECT_EQ(m.direction({0, 1, 0}), glm::vec3(0, 0, -1));  // their +y is our -z
  EXPECT_EQ(m.direction({1, 0, 0}), glm::vec3(1, 0, 0));
  EXPECT_EQ(m.handedness(), 1);
  // A rotation keeps cross products: right = forward x up is still right.
  const glm::vec3 f(0.3f, 0.9f, -0.1f), u(0, 0, 1);
  const glm::vec3 r = glm::cross(m.direction(f), m.direction(u));
  const glm::vec3 r2 = m.direction(glm::cross(f, u));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], r2[i], 1e-6f);
}

TEST(FrameMapping, ScalesAndTranslatesPointsButNotDirections) {
  const FrameMapping m({"x", "z", "-y"}, 100.f, {-1000.f, 5.f, 600.f});
  EXPECT_EQ(m.point({1, 2, 3}), glm::vec3(100 - 1000, 300 + 5, -200 + 600));
  EXPECT_EQ(m.direction({1, 2, 3}), glm::vec3(1, 3, -2));
  AilaLaineView v;
  v.position = {1, 2, 3};
  v.forward = {0, 1, 0};
  v.up = {0, 0, 1};
  v.fov = 73.5f;
  v.near = 0.01f;
  v.far = 100.f;
  const CameraPose p = m.pose(v);
  EXPECT_EQ(p.position, m.point(v.position));
  EXPECT_EQ(p.forward, glm::vec3(0, 0, -1));
  EXPECT_EQ(p.up, glm::vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(p.fov_y_deg, 73.5f);
  EXPECT_FLOAT_EQ(p.near, 1.f);
  EXPECT_FLOAT_EQ(p.far, 10000.f);
  EXPECT_NE(m.describe().find("(x, z, -y)"), std::string::npos) << m.describe();
}

TEST(FrameMapping, DetectsMirrors) {
  EXPECT_EQ(FrameMapping({"x", "z", "y"}, 1.f, {}).handedness(), -1);
  EXPECT_EQ(FrameMapping({"-x", "y", "z"}, 1.f, {}).handedness(), -1);
  EXPECT_EQ(FrameMapping({"y", "z", "x"}, 1.f, {}).handedness(), 1);
  EXPECT_EQ(FrameMapping({"+x", "-y", "-z"}, 1.f, {}).handedness(), 1);
  EXPECT_EQ(FrameMapping().handedness(), 1);
}

TEST(FrameMapping, RejectsBadAxesAndScales) {
  EXPECT_THROW(FrameMapping({"x", "x", "z"}, 1.f, {}), InputError);
  EXPECT_THROW(FrameMapping({"x", "w", "z"}, 1.f, {}), InputError);
  EXPECT_THROW(FrameMapping({"x", "--y", "z"}, 1.f, {}), InputError);
  EXPECT_THROW(FrameMapping({"x", "", "z"}, 1.f, {}), InputError);
  EXPECT_THROW(FrameMapping({"x", "y", "z"}, 0.f, {}), InputError);
  try {
    FrameMapping({"x", "yy", "z"}, 1.f, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("axis 1 is 'yy'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace oqbench
