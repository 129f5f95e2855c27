#pragma once
// Aila and Laine's while-while traversal kernels (HPG 2009, and their framework's Fermi kernels) as
// GLSL 4.5 compute shaders, on a GL context of their own on the same device as the OQ method (the
// [gl] backend and device): the comparison the thesis made, in one harness. One ray per
// invocation over the same binned-SAH Bvh (renderer/bvh) laid out as KernelBvh; the rays are the
// run's own (RayImage uploaded as it is; primary rays made on the GPU as the OQ method makes them);
// the ray-box and ray-triangle tests are the OQ method's robust float tests (ray_tests.glsl).
//
// Timing (FrameStats, PassClock: "timer_query" on a GPU, "cpu_finish" on llvmpipe):
//   upload    the rays into their buffer (none for primary rays) and the counters cleared
//   traverse  the dispatch: cast_ms
//   readback  the hits (or occlusion flags) back to the CPU
// Counters (GlKernelOptions::count_work): box_tests and tri_tests, counted as truth counts them
// (the root's box, both children of every inner node visited; every triangle of every leaf
// visited), so that with truth's leaf size and the plain kernel they equal truth's but for the
// float tests' answers at a box's or triangle's edge (docs/gl-kernels.md).
#include "reference/gl_kernels/kernel_bvh.hpp"
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/pass_clock.hpp"

#include <map>
#include <memory>
#include <string>

namespace oqbench::gl_kernels {

enum class Traversal { while_while, speculative_while_while };

struct GlKernelOptions {
  Traversal traversal = Traversal::while_while;
  // Count box and triangle tests (atomics, once per ray); false: the counters are left out.
  bool count_work = true;
  // Invocations a work group; fewer where the traversal stacks (in shared memory) would not fit.
  int local_size = 64;
  BvhBuildParams bvh;  // its leaf size: [reference] gl_max_leaf_triangles
  GlContextOptions context;
};

class GlTraversalKernel final : public RayCaster {
 public:
  // Creates the GL context (throws as GlContext does).
  explicit GlTraversalKernel(const GlKernelOptions& options);
  ~GlTraversalKernel() override;
  GlTraversalKernel(const GlTraversalKernel&) = delete;
  GlTraversalKernel& operator=(const GlTraversalKernel&) = delete;

  // "gl-while-while" or "gl-speculative-while-while".
  std::string name() const override;
  void build(const Scene& scene) override;
  // The Bvh's build_info() plus gl_kernel_nodes, gl_kernel_build_ms, gl_kernel_stack_size,
  // gl_kernel_local_size, gl_kernel_count_work.
  std::map<std::string, double> build_info() const override;
  // The GL context's facts (gl_backend, gl_renderer, ...), the clock, and whether the driver
  // has the subgroup vote the speculative kernel uses (gl_kernel_group_vote).
  std::map<std::string, std::string> description() const override;
  // gpu_scene_bytes (nodes, triangles), gpu_rays_bytes (rays, results, counters), gpu_total_bytes.
  std::map<std::string, double> memory_info() const override;

  void trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) override;
  void trace_closest(RaySet set, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) override;
  void trace_occluded(RaySet set, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) override;

  const Bvh& bvh() const { return bvh_; }
  const GlContextInfo& gl_info() const { return context_->info(); }

 private:
  // The program for (any hit, camera rays), compiled on first use.
  const GlShaderProgram& program(bool any_hit, bool camera);
  void begin_call();
  // The traversal stack's entries: at most one push a level, and the root.
  int stack_size() const { return bvh_.max_depth() + 2; }
  // Clears the counters ("upload", with the rays' upload when `rays` is given).
  void upload(const RayImage* rays);
  // Dispatches `count` rays ("traverse"), then reads `result_bytes` into `out` ("readback") and
  // reports the passes and counters into `stats`.
  void cast(const GlShaderProgram& p, std::size_t count, void* out, std::size_t result_bytes, FrameStats& stats);

  GlKernelOptions options_;
  std::unique_ptr<GlContext> context_;
  PassClock clock_;
  Bvh bvh_;
  KernelBvh layout_;
  GlBuffer nodes_, triangles_, rays_, results_, counters_;
  std::map<int, GlShaderProgram> programs_;
  int local_size_ = 64;  // what build() chose
  double build_ms_ = 0.0;
  bool built_ = false;
};

}  // namespace oqbench::gl_kernels
