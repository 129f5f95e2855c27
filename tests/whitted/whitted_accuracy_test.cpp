// Every Embree variant and the OQ method render the same Whitted image as the ground truth, on the
// default room (whitted_accuracy.hpp; the shipped configs' views: tests/bench/whitted_accuracy_configs_test.cpp).
#include "whitted_accuracy.hpp"
#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

using test::Case;
using test::expect_all_agree;

// The default room with a 3000-triangle knot, its light and its view.
Case default_room_case() {
  DefaultRoomParams p;
  p.object_triangles = 3000;
  Case k;
  k.scene = make_default_room(p);
  k.light = default_room_light();
  k.pose = default_room_camera();
  return k;
}

TEST(WhittedAccuracy, DefaultRoom) {
  expect_all_agree(default_room_case(), 128, 96, 130.0);  // measured 137.9 dB (float rounding)
}

// The OQ method on the same Whitted rays, frame after frame.
TEST(WhittedAccuracy, OqMethodDefaultRoom) {
  expect_all_agree(default_room_case(), 128, 96, 130.0, {"oq"}, 2);  // measured 139.1
}

}  // namespace
}  // namespace oqbench
