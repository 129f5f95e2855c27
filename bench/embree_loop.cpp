#include "bench/embree_loop.hpp"

#include "bench/camera_build.hpp"
#include "bench/run/run_setup.hpp"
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
  const auto path = make_camera_path(config.camera, default_pose(config.scene, scene));

  EmbreeLoopResult r;
  const Resolution cast = cast_resolution(config.render);
  r.width = cast.width;
  r.height = cast.height;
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
