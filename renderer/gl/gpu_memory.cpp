#include "renderer/gl/gpu_memory.hpp"

#include <algorithm>

namespace oqbench {

namespace {
GpuBytes g_bytes;
GpuPool g_current = GpuPool::other;
}  // namespace

const char* gpu_pool_name(GpuPool pool) {
  static const char* const names[kGpuPools] = {"other", "scene", "pairing", "gbuffer", "rays", "frame", "kernels"};
  return names[std::size_t(pool)];
}

GpuBytes gpu_bytes() { return g_bytes; }

void reset_gpu_peak() { g_bytes.peak = g_bytes.total; }

GpuPoolScope::GpuPoolScope(GpuPool pool) : saved_(g_current) { g_current = pool; }
GpuPoolScope::~GpuPoolScope() { g_current = saved_; }

GpuPool gpu_bytes_allocated(std::size_t bytes) {
  g_bytes.live[std::size_t(g_current)] += bytes;
  if (g_current == GpuPool::kernels) return g_current;  // kept apart (gpu_memory.hpp)
  g_bytes.total += bytes;
  g_bytes.peak = std::max(g_bytes.peak, g_bytes.total);
  g_bytes.peak_ever = std::max(g_bytes.peak_ever, g_bytes.total);
  return g_current;
}

void gpu_bytes_freed(GpuPool pool, std::size_t bytes) {
  g_bytes.live[std::size_t(pool)] -= bytes;
  if (pool != GpuPool::kernels) g_bytes.total -= bytes;
}

}  // namespace oqbench
