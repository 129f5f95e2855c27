#include "reference/embree_loop_kernel.hpp"

#include "reference/embree_device.hpp"
#include "reference/embree_scene.hpp"
#include "reference/ftz_daz.hpp"
#include "renderer/core/ray.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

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

EmbreeLoopKernel::EmbreeLoopKernel(const Scene& scene, bool robust, std::string_view isa, int width, int height)
    : scene_(std::make_unique<EmbreeScene>(scene, robust, embree_device(isa))),
      tiles_(width, height),
      t_(std::size_t(width) * std::size_t(height)),
      prim_(std::size_t(width) * std::size_t(height)) {}

EmbreeLoopKernel::~EmbreeLoopKernel() = default;

std::uint64_t EmbreeLoopKernel::cast(const PinholeCamera& camera) {
  std::atomic<std::uint64_t> hits{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_.count()), [&](const tbb::blocked_range<int>& range) {
    FtzDazScope ftz;
    std::uint64_t h = 0;
    for (int i = range.begin(); i != range.end(); ++i)
      h += cast_tile(scene_->handle(), camera, tiles_[i], t_.data(), prim_.data());
    hits += h;
  });
  return hits.load();
}

}  // namespace oqbench
