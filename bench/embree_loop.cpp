#include "bench/embree_loop.hpp"

#include "bench/camera_build.hpp"
#include "bench/run/run_setup.hpp"
#include "bench/scene_source.hpp"
#include "reference/embree_device.hpp"
#include "reference/embree_scene.hpp"
#include "reference/ftz_daz.hpp"
#include "reference/screen_tiles.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/stopwatch.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace oqbench {

namespace {

// One 16x16 tile in 4x4 blocks: fill a packet, rtcIntersect16, keep t and the primitive id.
std::uint64_t cast_tile(RTCScene scene, const PinholeCamera& camera, const ScreenTile& t, float* t_out,
                        unsigned* prim_out) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const glm::vec3 eye = camera.origin();
  const int width = camera.width();
  alignas(64) RTCRayHit16 p;
  alignas(64) int valid[16];
  std::uint64_t hits = 0;
  for (int by = t.y0; by < t.y1; by += 4)
    for (int bx = t.x0; bx < t.x1; bx += 4) {
      for (int i = 0; i < 16; ++i) {
        const int x = bx + i % 4, y = by + i / 4;
        valid[i] = x < t.x1 && y < t.y1 ? -1 : 0;
        const glm::vec3 d = camera.direction(x, y);
        p.ray.org_x[i] = eye.x;
        p.ray.org_y[i] = eye.y;
        p.ray.org_z[i] = eye.z;
        p.ray.tnear[i] = 0.f;
        p.ray.dir_x[i] = d.x;
        p.ray.dir_y[i] = d.y;
        p.ray.dir_z[i] = d.z;
        p.ray.time[i] = 0.f;
        p.ray.tfar[i] = kInfinity;
        p.ray.mask[i] = 0xFFFFFFFFu;
        p.ray.id[i] = 0;
        p.ray.flags[i] = 0;
        p.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene, &ctx, &p);
      for (int i = 0; i < 16; ++i) {
        if (!valid[i]) continue;
        const std::size_t px = std::size_t(by + i / 4) * std::size_t(width) + std::size_t(bx + i % 4);
        const bool hit = p.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        t_out[px] = hit ? p.ray.tfar[i] : kInfinity;
        prim_out[px] = hit ? p.hit.primID[i] : ~0u;
        hits += hit ? 1 : 0;
      }
    }
  return hits;
}

}  // namespace

EmbreeLoopResult run_embree_loop(const BenchConfig& config, int frames, int repeat, double idle_ms) {
  const Scene scene = load_scene(config.scene);
  const auto path = make_camera_path(config.camera, default_pose(config.scene, scene));
  const EmbreeScene embree(scene, config.reference.embree_robust, embree_device(config.reference.embree_isa));

  EmbreeLoopResult r;
  const Resolution cast = cast_resolution(config.render);
  r.width = cast.width;
  r.height = cast.height;
  r.rays_per_frame = std::uint64_t(r.width) * std::uint64_t(r.height);
  std::vector<float> t(r.rays_per_frame);
  std::vector<unsigned> prim(r.rays_per_frame);
  const ScreenTiles tiles(r.width, r.height);
  const int n = frames > 0 ? std::min(frames, path->frames()) : path->frames();
  for (int f = 0; f < n; ++f) {
    const PinholeCamera camera(path->at(f), r.width, r.height);
    for (int k = 0; k < std::max(1, repeat); ++k) {
      if (idle_ms > 0.0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(idle_ms));
      std::atomic<std::uint64_t> hits{0};
      const Stopwatch clock;
      tbb::parallel_for(tbb::blocked_range<int>(0, tiles.count()), [&](const tbb::blocked_range<int>& range) {
        FtzDazScope ftz;
        std::uint64_t h = 0;
        for (int i = range.begin(); i != range.end(); ++i)
          h += cast_tile(embree.handle(), camera, tiles[i], t.data(), prim.data());
        hits += h;
      });
      r.frame_ms.push_back(clock.ms());
      r.frame_hits.push_back(hits.load());
    }
  }
  return r;
}

}  // namespace oqbench
