#pragma once
// What the project's GL objects hold on the GPU: every GlTexture2D and GlBuffer adds its storage
// (width x height x the format's texel size over its mip levels; a buffer's size) to the pool that
// was current where it was allocated, and gives it back when it is freed or resized. Per pool, the
// live bytes; over all pools, the live bytes and their peak since the last reset. These are the
// bytes the storage requires; a driver may pad textures or round buffers up, so the memory it
// really reserves can be somewhat larger. Single-threaded like the GL contexts that use it.
//
// Pools are set with a GpuPoolScope around the code that creates objects (the innermost scope
// wins; a GlBuffer that is resized later stays in the pool it was created in):
// the OQ method puts its scene buffers in `scene`, its pairing targets in `pairing`, the frame
// path's G-buffer in `gbuffer`, ray textures in `rays` and the frame path's other targets in
// `frame` (run.json's gpu_bytes; docs/output.md). The GL traversal kernels (reference/gl_kernels),
// another method in the same process, put theirs in `kernels`, which is kept apart: its bytes are
// not in `total` nor the peaks, so the OQ method's figures are its own.
#include <array>
#include <cstddef>
#include <cstdint>

namespace oqbench {

enum class GpuPool : std::uint8_t { other, scene, pairing, gbuffer, rays, frame, kernels };
inline constexpr std::size_t kGpuPools = 7;
const char* gpu_pool_name(GpuPool pool);  // "other", "scene", ...

struct GpuBytes {
  std::array<std::uint64_t, kGpuPools> live{};  // per pool, by GpuPool index
  std::uint64_t total = 0;                      // live bytes of every pool but `kernels`
  std::uint64_t peak = 0;                       // the largest total since reset_gpu_peak()
  std::uint64_t peak_ever = 0;                  // the largest total since the process started
  std::uint64_t of(GpuPool p) const { return live[std::size_t(p)]; }
};

GpuBytes gpu_bytes();
// Starts a new peak at the current total (e.g. at the start of a frame's cast).
void reset_gpu_peak();

// The pool that allocations made while it lives go to.
class GpuPoolScope {
 public:
  explicit GpuPoolScope(GpuPool pool);
  ~GpuPoolScope();
  GpuPoolScope(const GpuPoolScope&) = delete;
  GpuPoolScope& operator=(const GpuPoolScope&) = delete;

 private:
  GpuPool saved_;
};

// For GlTexture2D and GlBuffer: records `bytes` in the current pool and returns that pool; gives
// `bytes` back to `pool`.
GpuPool gpu_bytes_allocated(std::size_t bytes);
void gpu_bytes_freed(GpuPool pool, std::size_t bytes);

}  // namespace oqbench
