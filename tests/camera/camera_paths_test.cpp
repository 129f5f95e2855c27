// Static views, view sequences, keyframed paths and orbits.
#include "renderer/camera/keyframe_path.hpp"
#include "renderer/camera/orbit_path.hpp"
#include "renderer/camera/static_path.hpp"
#include "renderer/camera/view_sequence_path.hpp"
#include "renderer/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace oqbench {
namespace {

void expect_same(const CameraPose& a, const CameraPose& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.forward, b.forward);
  EXPECT_EQ(a.up, b.up);
  EXPECT_EQ(a.fov_y_deg, b.fov_y_deg);
  EXPECT_EQ(a.near, b.near);
  EXPECT_EQ(a.far, b.far);
}

CameraPose pose_at(glm::vec3 pos, glm::vec3 fwd) {
  CameraPose p;
  p.position = pos;
  p.forward = fwd;
  return p;
}

TEST(StaticPath, RepeatsOneViewForEveryFrame) {
  const CameraPose p = pose_at({1, 2, 3}, {0, 0, 1});
  const StaticPath path(p, 50);
  EXPECT_EQ(path.frames(), 50);
  for (int f = 0; f < 50; ++f) expect_same(path.at(f), p);
  EXPECT_THROW(path.at(50), std::out_of_range);
  EXPECT_THROW(path.at(-1), std::out_of_range);
  EXPECT_THROW(StaticPath(p, 0), InputError);
  EXPECT_THROW(StaticPath(pose_at({0, 0, 0}, {0, 0, 0}), 1), InputError);
  CameraPose wide = p;
  wide.fov_y_deg = 180.f;
  EXPECT_THROW(StaticPath(wide, 1), InputError);
}

TEST(ViewSequencePath, HoldsEachViewForAnEqualShare) {
  std::vector<CameraPose> views;
  for (int i = 0; i < 5; ++i) views.push_back(pose_at({float(i), 0, 0}, {0, 0, -1}));
  const ViewSequencePath path(views, 50);
  std::vector<int> count(5, 0);
  for (int f = 0; f < 50; ++f) ++count[std::size_t(path.view_of(f))];
  for (int c : count) EXPECT_EQ(c, 10);
  EXPECT_EQ(path.at(0).position.x, 0.f);
  EXPECT_EQ(path.at(49).position.x, 4.f);
  const ViewSequencePath one_each(views, 5);
  for (int f = 0; f < 5; ++f) expect_same(one_each.at(f), views[std::size_t(f)]);
  EXPECT_THROW(ViewSequencePath(views, 4), InputError);  // a view would be skipped
  EXPECT_THROW(ViewSequencePath({}, 4), InputError);
}

std::vector<Keyframe> walk() {
  std::vector<Keyframe> k(4);
  const glm::dvec3 pos[] = {{0, 1, 0}, {2, 1, 0.5}, {4, 1.2, 0}, {4.5, 1, -3}};
  const glm::dvec3 look[] = {{5, 1, 0}, {6, 1, 1}, {5, 1, -5}, {0, 1, -6}};
  const float fov[] = {60, 70, 70, 40};
  for (std::size_t i = 0; i < 4; ++i) {
    k[i].time = double(i);
    k[i].view.position = pos[i];
    k[i].view.look_at = look[i];
    k[i].view.fov_y_deg = fov[i];
  }
  return k;
}

TEST(KeyframePath, PassesThroughEveryKeyframeExactly) {
  const std::vector<Keyframe> keys = walk();
  const KeyframePath path(keys, 31);  // frames 0, 10, 20, 30 are the keyframes
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const CameraPose p = path.at(int(i) * 10);
    EXPECT_EQ(p.position, glm::vec3(keys[i].view.position));
    EXPECT_EQ(p.forward, glm::vec3(*keys[i].view.look_at - keys[i].view.position));
    EXPECT_EQ(p.fov_y_deg, keys[i].view.fov_y_deg);
  }
}

TEST(KeyframePath, HonoursGivenTimes) {
  std::vector<Keyframe> keys = walk();
  keys[1].time = 0.2;                 // the second keyframe early
  const KeyframePath path(keys, 16);  // frame f at time f / 5
  EXPECT_EQ(path.at(1).position, glm::vec3(keys[1].view.position));
  EXPECT_DOUBLE_EQ(path.time_of(1), 0.2);
  EXPECT_EQ(path.at(15).position, glm::vec3(keys[3].view.position));
}

TEST(KeyframePath, MovesContinuouslyWithContinuousVelocity) {
  const KeyframePath path(walk(), 2);
  const double h = 1e-3;  // poses are floats: a smaller step would measure rounding
  auto pos = [&](double t) { return glm::dvec3(path.at_time(t).position); };
  auto look = [&](double t) {
    const CameraPose p = path.at_time(t);
    return glm::dvec3(p.position + p.forward);
  };
  for (double t : {1.0, 2.0}) {
    const glm::dvec3 vl = (pos(t) - pos(t - h)) / h, vr = (pos(t + h) - pos(t)) / h;
    EXPECT_NEAR(glm::length(vl - vr), 0.0, 0.02 * glm::length(vl)) << "position velocity jumps at t = " << t;
    const glm::dvec3 wl = (look(t) - look(t - h)) / h, wr = (look(t + h) - look(t)) / h;
    EXPECT_NEAR(glm::length(wl - wr), 0.0, 0.02 * glm::length(wl)) << "look-at velocity jumps at t = " << t;
  }
  // No jumps between frames of a dense sampling: steps are bounded by the keyframe spacing.
  const KeyframePath dense(walk(), 301);
  for (int f = 1; f < 301; ++f) {
    const float step = glm::length(dense.at(f).position - dense.at(f - 1).position);
    EXPECT_LT(step, 0.1f) << "frame " << f;
    EXPECT_GT(step, 0.f) << "frame " << f;
  }
}

TEST(KeyframePath, FovDoesNotOvershoot) {
  const KeyframePath path(walk(), 301);
  for (int f = 0; f < 301; ++f) {
    const float fov = path.at(f).fov_y_deg;
    EXPECT_GE(fov, 40.f);
    EXPECT_LE(fov, 70.f);
    if (f >= 100 && f <= 200) {
      EXPECT_FLOAT_EQ(fov, 70.f);  // between two keyframes of 70
    }
  }
}

TEST(KeyframePath, UpIsInterpolatedAndNormalised) {
  std::vector<Keyframe> keys = walk();
  keys[3].view.up = {1, 1, 0};
  const KeyframePath path(keys, 31);
  EXPECT_NEAR(glm::length(path.at(25).up), 1.f, 1e-6f);
  EXPECT_GT(path.at(25).up.x, 0.f);
  EXPECT_EQ(path.at(10).up, glm::vec3(0, 1, 0));
}

TEST(KeyframePath, PansInPlace) {
  std::vector<Keyframe> keys(3);
  for (std::size_t i = 0; i < 3; ++i) {
    keys[i].time = double(i);
    keys[i].view.position = {1, 2, 3};
  }
  keys[0].view.look_at = glm::dvec3(5, 2, 3);
  keys[1].view.look_at = glm::dvec3(1, 2, -1);
  keys[2].view.look_at = glm::dvec3(-3, 2, 3);
  const KeyframePath path(keys, 21);
  for (int f = 0; f < 21; ++f) {
    const CameraPose p = path.at(f);
    EXPECT_EQ(p.position, glm::vec3(1, 2, 3)) << f;
    EXPECT_GT(glm::length(p.forward), 0.f) << f;
    EXPECT_NEAR(p.forward.y, 0.f, 1e-6f) << f;
  }
}

TEST(KeyframePath, RejectsBadKeyframes) {
  std::vector<Keyframe> keys = walk();
  EXPECT_THROW(KeyframePath({keys[0]}, 10), InputError);
  keys[2].time = keys[1].time;
  EXPECT_THROW(KeyframePath(keys, 10), InputError);
  keys = walk();
  keys[1].view.look_at = keys[1].view.position;
  EXPECT_THROW(KeyframePath(keys, 10), InputError);
}

TEST(OrbitPath, CirclesTheCentreLookingAtIt) {
  Orbit o;
  o.center = {1, 2, 3};
  o.radius = 4.f;
  o.height = 1.5f;
  o.look_at = o.center;
  o.start_deg = 0.f;
  o.end_deg = 90.f;
  const OrbitPath path(o, 3);
  for (int f = 0; f < 3; ++f) {
    const CameraPose p = path.at(f);
    const glm::vec3 rel = p.position - o.center;
    EXPECT_NEAR(rel.y, 1.5f, 1e-5f);
    EXPECT_NEAR(std::hypot(rel.x, rel.z), 4.f, 1e-5f);
    const glm::vec3 to_centre = glm::normalize(o.center - p.position);
    EXPECT_NEAR(glm::dot(glm::normalize(p.forward), to_centre), 1.f, 1e-6f);
    EXPECT_EQ(p.up, glm::vec3(0, 1, 0));
  }
  EXPECT_NEAR(path.at(0).position.x, 5.f, 1e-5f);  // angle 0 along +X
  // +90 degrees right-handed about +Y takes +X to -Z.
  EXPECT_NEAR(path.at(2).position.z, 3.f - 4.f, 1e-5f);
  EXPECT_NEAR(path.angle_deg(1), 45.0, 1e-12);
}

TEST(OrbitPath, WorksAboutOtherUpAxes) {
  Orbit o;
  o.up = {0, 0, 2};
  o.radius = 2.f;
  o.end_deg = 90.f;
  const OrbitPath path(o, 2);
  EXPECT_NEAR(path.at(0).position.x, 2.f, 1e-6f);
  EXPECT_NEAR(path.at(1).position.y, 2.f, 1e-6f);  // +90 about +Z takes +X to +Y
  EXPECT_EQ(path.at(1).up, glm::vec3(0, 0, 1));
  o.up = {1, 0, 0};
  const OrbitPath side(o, 2);
  EXPECT_NEAR(side.at(0).position.z, 2.f, 1e-6f);  // reference axis +Z when up is X
  o.radius = 0.f;
  EXPECT_THROW(OrbitPath(o, 2), InputError);
  o.radius = 1.f;
  o.up = {0, 0, 0};
  EXPECT_THROW(OrbitPath(o, 2), InputError);
}

}  // namespace
}  // namespace oqbench
