// Fuzz target "config": the TOML config and the --set overrides (bench/config), then every part
// of a run's set-up that reads them without a GPU or a scene file: the camera path
// (bench/camera_config), the [shading] table, the materials for ray tracing and the ray plan,
// all on the embedded default room (made once).
// Input: the config text, optionally followed by a line "%%set" and one --set assignment a line.
// The config is written as c.toml in a scratch folder, which is also the scenes folder.
// What must hold: either an oqbench::InputError, or a camera path whose every sampled frame has a
// finite pose.
#include "bench/camera_build.hpp"
#include "bench/config.hpp"
#include "bench/scene_source.hpp"
#include "bench/whitted_config.hpp"
#include "fuzz/fuzz_support.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/plan/ray_plan.hpp"
#include "renderer/scene/default_room.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace {

void require(bool ok, const char* what) { oqbench::fuzz::require(ok, "config", what); }

using oqbench::fuzz::finite;

void set_up(const oqbench::BenchConfig& config) {
  static const oqbench::Scene room = oqbench::make_default_room();
  const auto path = oqbench::make_camera_path(config.camera, oqbench::default_pose(config.scene, room));
  const int frames = path->frames();
  require(frames >= 1, "a path has a frame");
  for (int f : {0, frames / 2, frames - 1}) {
    const oqbench::CameraPose pose = path->at(f);
    require(finite(pose.position) && finite(pose.forward) && finite(pose.up) && std::isfinite(pose.fov_y_deg) &&
                std::isfinite(pose.near) && std::isfinite(pose.far),
            "a finite pose");
  }
  oqbench::check_shading_materials(config.shading, room);
  const auto optics = oqbench::scene_optics(room, config.shading);
  (void)oqbench::make_ray_plan(room, optics, oqbench::scene_light(config.scene, room), config.run.ray_types,
                               config.run.ray_types_explicit, config.render.max_depth);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = oqbench::fuzz;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string_view> parts = fz::split_parts(input, "%%set", 2);
  const auto file = fz::write_scratch("c.toml", parts[0]);
  std::vector<std::string> overrides;
  if (parts.size() > 1) {
    std::string_view rest = parts[1];
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      overrides.emplace_back(rest.substr(0, nl));
      rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    }
  }
  try {
    set_up(oqbench::load_config(file, overrides, fz::scratch_dir()));
  } catch (const oqbench::InputError&) {
    // a one-line error for the user: what bad input must give
  }
  return 0;
}
