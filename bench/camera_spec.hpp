#pragma once
// The [camera] section as read (bench/camera_config.hpp): every key checked; the view keys it
// leaves out stay open until the scene, whose own view supplies them, is loaded
// (bench/camera_build.hpp makes the path then).
#include "bench/config_site.hpp"
#include "renderer/camera/orbit_path.hpp"
#include "renderer/core/pinhole_camera.hpp"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace oqbench {

// The view keys of one table as given (position, look_at | forward, up, fov, near, far); a key
// left out is unset and comes from the view before it: the [camera] keys for the first keyframe,
// the previous keyframe for the others, the scene's own view for [camera].
struct ViewKeys {
  std::optional<glm::dvec3> position;
  std::optional<glm::dvec3> look_at;  // at most one of look_at and forward
  std::optional<glm::dvec3> forward;
  std::optional<glm::vec3> up;
  std::optional<float> fov;
  std::optional<double> near, far;  // as written (checked against each other once both are known)
  ConfigSite site;                  // the table they are in
};

struct KeyframeSpec {
  double time = 0.0;  // as given, or the keyframe's index (evenly spaced)
  ViewKeys view;
};

enum class CameraPathType { static_view, keyframes, orbit, signature };

struct CameraSpec {
  CameraPathType type = CameraPathType::static_view;
  int frames = 50;
  // static: the view; keyframes: the first keyframe's defaults; orbit: up, fov, near and far.
  ViewKeys view;
  std::vector<KeyframeSpec> keyframes;      // keyframes: at least 2
  Orbit orbit;                              // orbit: all but up, fov, near and far (from `view`)
  std::vector<CameraPose> signature_views;  // signature: the decoded and mapped views
  ConfigSite site;                          // [camera]
};

}  // namespace oqbench
