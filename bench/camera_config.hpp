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
#include "bench/config_table.hpp"
#include "renderer/camera/camera_path.hpp"

#include <memory>

namespace oqbench {

// `defaults` supplies the value of every view key the table leaves out (position, forward, up, fov,
// near, far), e.g. the scene's own view; without it CameraPose's defaults apply.
std::unique_ptr<CameraPath> parse_camera_config(ConfigTable& camera_table, const CameraPose& defaults);
std::unique_ptr<CameraPath> parse_camera_config(ConfigTable& camera_table);

// Throws InputError "<where>: camera: the position in frame N (...) is beyond +-1e17, ..." for
// the first frame whose position is outside kMaxCoordinate (renderer/core/coordinate_range.hpp).
void check_camera_range(const CameraPath& path, const std::string& where);

// For a scene whose config has no [camera] section: `pose` (e.g. a scene's built-in view) repeated.
std::unique_ptr<CameraPath> default_camera_path(const CameraPose& pose, int frames);

}  // namespace oqbench
