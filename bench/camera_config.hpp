#pragma once
// The [camera] section of a config: which camera path a run uses. The keys, their defaults and
// meaning are listed in docs/configuration.md ("Camera paths"); in short
//   type = "static" | "keyframes" | "orbit" | "signature"   (default "static"),  frames = 50
//   static:    position, look_at | forward, up, fov, near, far
//   keyframes: [[camera.keyframes]] with time, position, look_at | forward, up, fov, near, far
//              (each defaults to the previous keyframe's value, the first to the [camera] value)
//   orbit:     center, radius, height, start_angle, end_angle, up, look_at, fov, near, far
//   signature: signature | signatures (Aila-Laine strings), axes, scale, translate
// Unknown keys (including keys of another type) and wrong types are InputErrors naming the key.
#include "bench/camera_spec.hpp"
#include "bench/config_table.hpp"

namespace oqbench {

// Reads and checks the [camera] table: every key, and all that does not need the scene's own view
// (a path that takes no key from it is built and checked whole: bench/camera_build.hpp).
CameraSpec parse_camera_spec(ConfigTable& camera_table);

}  // namespace oqbench
