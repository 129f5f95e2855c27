#include "bench/camera_build.hpp"

#include "renderer/camera/camera_view.hpp"
#include "renderer/camera/keyframe_path.hpp"
#include "renderer/camera/orbit_path.hpp"
#include "renderer/camera/pose_check.hpp"
#include "renderer/camera/static_path.hpp"
#include "renderer/camera/view_sequence_path.hpp"
#include "renderer/core/coordinate_range.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

namespace oqbench {

namespace {

std::string up_parallel() { return std::string(kUpParallelToView) + ": give an up across it"; }

ViewKeys keys_of(const CameraPose& pose) {
  const CameraView v = view_of(pose);
  ViewKeys k;
  k.position = v.position;
  k.forward = v.forward;
  k.up = v.up;
  k.fov = v.fov_y_deg;
  k.near = double(v.near);
  k.far = double(v.far);
  return k;
}

// The keys `given` has, else those of `base` (the view before it; unset where neither has a key).
// far must exceed near once both are known; the result keeps them as the float the view stores.
ViewKeys over(const ViewKeys& given, const ViewKeys& base) {
  ViewKeys v = base;
  v.site = given.site;
  if (given.position) v.position = given.position;
  if (given.look_at) {
    v.look_at = given.look_at;
    v.forward.reset();
  } else if (given.forward) {
    v.forward = given.forward;
    v.look_at.reset();
  }
  if (given.up) v.up = given.up;
  if (given.fov) v.fov = given.fov;
  if (given.near) v.near = given.near;
  if (given.far) v.far = given.far;
  if (v.near && v.far && !(*v.far > *v.near))
    given.site.fail("far", fmt::format("must be greater than near = {} (got {})", *v.near, *v.far));
  if (v.near) v.near = double(float(*v.near));
  if (v.far) v.far = double(float(*v.far));
  return v;
}

bool lens_known(const ViewKeys& v) { return v.up && v.fov && v.near && v.far; }
bool view_known(const ViewKeys& v) { return v.position && (v.look_at || v.forward) && lens_known(v); }

CameraView view_of_keys(const ViewKeys& k) {
  CameraView v;
  v.position = *k.position;
  v.look_at = k.look_at;
  if (k.forward) v.forward = *k.forward;
  v.up = *k.up;
  v.fov_y_deg = *k.fov;
  v.near = float(*k.near);
  v.far = float(*k.far);
  return v;
}

// Each returns null when a key it needs is unknown (no scene view given yet).
std::unique_ptr<CameraPath> static_path(const CameraSpec& s, const ViewKeys& defaults) {
  const ViewKeys v = over(s.view, defaults);
  if (!view_known(v)) return nullptr;
  const CameraPose p = pose_of(view_of_keys(v));
  if (glm::length(p.forward) <= 0.f) s.view.site.fail("look_at", "equals position: the camera would look nowhere");
  if (up_parallel_to_view(p)) s.view.site.fail("up", up_parallel());
  return std::make_unique<StaticPath>(p, s.frames);
}

std::unique_ptr<CameraPath> keyframe_path(const CameraSpec& s, const ViewKeys& defaults) {
  ViewKeys view = over(s.view, defaults);
  bool known = true;
  std::vector<Keyframe> keys;
  for (const KeyframeSpec& k : s.keyframes) {
    view = over(k.view, view);
    known = known && view_known(view);
    if (known) keys.push_back(Keyframe{k.time, view_of_keys(view)});
  }
  if (!known) return nullptr;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const CameraView& v = keys[i].view;
    if (v.look_at && glm::length(*v.look_at - v.position) <= 0.0)
      s.keyframes[i].view.site.fail("look_at", "equals position: the camera would look nowhere");
    if (up_parallel_to_view(pose_of(v))) s.keyframes[i].view.site.fail("up", up_parallel());
  }
  try {
    return std::make_unique<KeyframePath>(std::move(keys), s.frames);
  } catch (const InputError& e) {
    s.site.fail("keyframes", e.what());
  }
}

std::unique_ptr<CameraPath> orbit_path(const CameraSpec& s, const ViewKeys& defaults) {
  const ViewKeys lens = over(s.view, defaults);
  if (!lens_known(lens)) return nullptr;
  Orbit o = s.orbit;
  o.up = *lens.up;
  o.fov_y_deg = *lens.fov;
  o.near = float(*lens.near);
  o.far = float(*lens.far);
  try {
    return std::make_unique<OrbitPath>(o, s.frames);
  } catch (const InputError& e) {
    s.site.fail("look_at", e.what());  // the poses left to fail: look_at on the circle, or straight along up
  }
}

std::unique_ptr<CameraPath> signature_path(const CameraSpec& s) {
  try {
    return std::make_unique<ViewSequencePath>(s.signature_views, s.frames);
  } catch (const InputError& e) {
    s.site.fail("frames", e.what());
  }
}

std::unique_ptr<CameraPath> path_of(const CameraSpec& s, const ViewKeys& defaults) {
  switch (s.type) {
    case CameraPathType::static_view: return static_path(s, defaults);
    case CameraPathType::keyframes: return keyframe_path(s, defaults);
    case CameraPathType::orbit: return orbit_path(s, defaults);
    case CameraPathType::signature: return signature_path(s);
  }
  return nullptr;
}

// The camera's position in every frame within kMaxCoordinate, so that no ray Embree is given can
// fail its validity assertion.
void check_camera_range(const CameraPath& path, const std::string& where) {
  for (int f = 0; f < path.frames(); ++f) {
    const glm::vec3 p = path.at(f).position;
    if (!within_coordinate_range(p))
      throw InputError(
          fmt::format("{}: camera: the position in frame {} ({:.3g}, {:.3g}, {:.3g}) is beyond "
                      "+-{:.0e}, the range within which every ray stays valid for Embree",
                      where, f, p.x, p.y, p.z, double(kMaxCoordinate)));
  }
}

}  // namespace

std::unique_ptr<CameraPath> make_camera_path(const CameraSpec& spec, const CameraPose& defaults) {
  std::unique_ptr<CameraPath> path = path_of(spec, keys_of(defaults));
  check_camera_range(*path, spec.site.location());
  return path;
}

void check_camera_spec(const CameraSpec& spec) {
  if (const std::unique_ptr<CameraPath> path = path_of(spec, ViewKeys{}))
    check_camera_range(*path, spec.site.location());
}

}  // namespace oqbench
