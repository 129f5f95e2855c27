#pragma once
// Turns a [scene] config into a Scene, its point light and a default view.
#include "bench/config.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/scene.hpp"

namespace oqbench {

// Throws InputError for a scene without a triangle of non-zero area. `stats`: where to put the
// scene's statistics (counted once, for that check), if wanted.
Scene load_scene(const SceneConfig& config, SceneStats* stats = nullptr);
// [scene] light if given; else the builtin scene's own; else a point below the top of the bounds
// (centre in x and z, 90% of the height in y).
glm::vec3 scene_light(const SceneConfig& config, const Scene& scene);
// Throws InputError "<where>: scene.light (...) is beyond +-1e17, ..." for a light outside
// kMaxCoordinate (renderer/core/coordinate_range.hpp), where no ray Embree is given stays valid.
void check_light_range(const glm::vec3& light, const std::string& where);
// The view used when the config has no [camera] position: the builtin scene's own camera, else a
// view of the whole bounding box from its +z side.
CameraPose default_pose(const SceneConfig& config, const Scene& scene);

}  // namespace oqbench
