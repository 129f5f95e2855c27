#pragma once
// Validation shared by the camera paths: a pose the ray generation and the rasterization passes can
// use (finite, a non-zero forward, an up not parallel to it, 0 < fov < 180, 0 < near < far). Failures are InputErrors whose
// message starts with `what` (e.g. "keyframe 2").
#include "renderer/core/pinhole_camera.hpp"

#include <string_view>

namespace oqbench {

void check_pose(const CameraPose& pose, std::string_view what);
// True when up is (within a sine of 1e-6) parallel to the non-zero view direction; what is wrong
// then, for a message that names up first.
bool up_parallel_to_view(const CameraPose& pose);
inline constexpr const char* kUpParallelToView =
    "is parallel to the view direction, which leaves the image's orientation undefined";
// Throws InputError unless frames >= 1.
void check_frame_count(int frames);

}  // namespace oqbench
