#include "bench/scene_source.hpp"

#include "renderer/core/coordinate_range.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/scene/obj_loader.hpp"

#include <fmt/format.h>

namespace oqbench {

namespace {
bool builtin(const SceneConfig& c) { return c.resolved.empty(); }
}  // namespace

Scene load_scene(const SceneConfig& config, SceneStats* stats) {
  Scene s;
  if (builtin(config)) {
    DefaultRoomParams p;
    p.object_triangles = std::size_t(config.object_triangles);
    s = make_default_room(p);
  } else {
    s = load_obj(config.resolved);
  }
  s.name = config.name;
  const SceneStats st = s.stats();
  if (st.triangles == st.degenerate_triangles)
    throw InputError(
        fmt::format("{}: the scene has no triangle of non-zero area ({} triangles, {} degenerate): "
                    "nothing for a ray to hit",
                    config.resolved.string(), st.triangles, st.degenerate_triangles));
  if (!within_coordinate_range(st.bounds.lo) || !within_coordinate_range(st.bounds.hi))
    throw InputError(fmt::format(
        "{}: the scene's coordinates reach {:.3g}, beyond +-{:.0e}, the range within which every ray stays valid "
        "for Embree (bounds ({:.3g}, {:.3g}, {:.3g}) - ({:.3g}, {:.3g}, {:.3g})); scale or move the scene",
        builtin(config) ? config.path : config.resolved.string(),
        std::max(max_abs_coordinate(st.bounds.lo), max_abs_coordinate(st.bounds.hi)), double(kMaxCoordinate),
        st.bounds.lo.x, st.bounds.lo.y, st.bounds.lo.z, st.bounds.hi.x, st.bounds.hi.y, st.bounds.hi.z));
  if (stats) *stats = st;
  return s;
}

glm::vec3 scene_light(const SceneConfig& config, const Scene& scene) {
  if (config.light) return *config.light;
  if (builtin(config)) return default_room_light();
  const Bounds b = scene.bounds();
  const glm::vec3 c = b.center();
  return {c.x, b.lo.y + 0.9f * (b.hi.y - b.lo.y), c.z};
}

void check_light_range(const glm::vec3& light, const std::string& where) {
  if (!within_coordinate_range(light))
    throw InputError(
        fmt::format("{}: scene.light ({:.3g}, {:.3g}, {:.3g}) is beyond +-{:.0e}, the range within "
                    "which every ray stays valid for Embree",
                    where, light.x, light.y, light.z, double(kMaxCoordinate)));
}

CameraPose default_pose(const SceneConfig& config, const Scene& scene) {
  if (builtin(config)) return default_room_camera();
  const Bounds b = scene.bounds();
  const glm::vec3 e = b.extent();
  const float r = std::max({e.x, e.y, e.z});
  CameraPose pose;
  pose.position = b.center() + glm::vec3(0.f, 0.1f * e.y, 0.5f * e.z + 1.2f * r);
  pose.forward = b.center() - pose.position;
  pose.up = {0.f, 1.f, 0.f};
  pose.fov_y_deg = 50.f;
  pose.near = 1e-3f * r;
  pose.far = 10.f * r;
  return pose;
}

}  // namespace oqbench
