#include "bench/embree_loop.hpp"

#include "bench/camera_config.hpp"
#include "bench/config_table.hpp"
#include "bench/scene_source.hpp"
#include "reference/embree_loop_kernel.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace oqbench {

EmbreeLoopResult run_embree_loop(const BenchConfig& config, int frames, int repeat, double idle_ms) {
  const Scene scene = load_scene(config.scene);
  toml::table camera_table = config.camera;
  ConfigTable camera_reader(camera_table, "camera", config.file, config.positions.get());
  const auto path = parse_camera_config(camera_reader, default_pose(config.scene, scene));
  check_camera_range(*path, config_location(config.file, config.positions.get(), "camera"));

  EmbreeLoopResult r;
  const double s = config.render.resolution_scale;
  r.width = std::max(1, int(std::lround(config.render.width * s)));
  r.height = std::max(1, int(std::lround(config.render.height * s)));
  r.rays_per_frame = std::uint64_t(r.width) * std::uint64_t(r.height);
  EmbreeLoopKernel kernel(scene, config.reference.embree_robust, config.reference.embree_isa, r.width, r.height);
  const int n = frames > 0 ? std::min(frames, path->frames()) : path->frames();
  for (int f = 0; f < n; ++f) {
    const PinholeCamera camera(path->at(f), r.width, r.height);
    for (int k = 0; k < std::max(1, repeat); ++k) {
      if (idle_ms > 0.0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(idle_ms));
      const Stopwatch clock;
      const std::uint64_t hits = kernel.cast(camera);
      r.frame_ms.push_back(clock.ms());
      r.frame_hits.push_back(hits);
    }
  }
  return r;
}

}  // namespace oqbench
