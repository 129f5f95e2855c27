#pragma once
// The camera path of a [camera] section (bench/camera_spec.hpp), its open view keys taken from
// the scene's own view (bench/scene_source.hpp default_pose). What only the scene's view makes
// wrong (far below its near, a look_at at its position, a keyframe or orbit pose it makes unusable)
// is an InputError naming the key, as is a camera position beyond kMaxCoordinate
// (renderer/core/coordinate_range.hpp) in any frame.
#include "bench/camera_spec.hpp"
#include "renderer/camera/camera_path.hpp"

#include <memory>

namespace oqbench {

// `defaults` supplies every view key the section leaves out (position, forward, up, fov, near,
// far); CameraPose's own defaults when no scene is given.
std::unique_ptr<CameraPath> make_camera_path(const CameraSpec& spec, const CameraPose& defaults = {});

// What can be checked before the scene is loaded: every pair of keys that are both given, and a
// path that takes nothing from the scene's view is built and checked whole (then dropped).
void check_camera_spec(const CameraSpec& spec);

}  // namespace oqbench
