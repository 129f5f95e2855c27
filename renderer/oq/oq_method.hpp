#pragma once
// The OQ method as a RayCaster: ray casting inside the OpenGL rasterization pipeline by pairing BVH
// nodes with screen patches through occlusion queries (renderer/oq/pairing.hpp), on a headless
// GL 4.5 core context. One query-pair hierarchy per ray type (primary, shadow, closest), kept
// across frames while temporal_coherence is on.
//
// Timing (FrameStats, clock from PassClock: "timer_query" on a GPU, "cpu_finish" on llvmpipe):
//   upload          clearing the hit target and, for shadow/closest rays, uploading the RayImage
//                   into the RGBA32F origin/direction textures
//   merge, render_visible, query, render_new   the four steps of the pairing (merge is CPU work
//                   and always timed with the CPU clock)
//   query_wait      CPU time blocked on unready query results (part of "query")
//   readback        copying the hits back to the CPU
//   cast_ms = merge + render_visible + query + render_new (upload and readback excluded, as the
//   Embree tracers' cast time excludes building their ray packets and storing hits).
// Counters: queries, queries_visible, qph_pairs, qph_leaves (after the frame), pairs_rendered,
//   box_tests  ray-box (slab) tests: one per active fragment of every query pass, plus one per
//              active fragment of every render pass (which skips the triangle loop on a miss),
//   tri_tests  ray-triangle tests actually run in the render passes,
//   both counted by the shaders with atomicAdd into an SSBO (OqParams::gpu_counters, the default);
//   without GPU counters they are estimated on the CPU from the patch rectangles (a pixel-aligned
//   rectangle rasterizes exactly its pixels) and a summed-area table of the active rays: box_tests
//   is then still exact, tri_tests = active fragments x node triangles, an upper bound.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/pass_clock.hpp"
#include "renderer/oq/gpu_scene.hpp"
#include "renderer/oq/oq_params.hpp"
#include "renderer/oq/pair_passes.hpp"
#include "renderer/oq/pair_programs.hpp"
#include "renderer/oq/pairing.hpp"
#include "renderer/oq/screen_patch_hierarchy.hpp"

#include <map>
#include <memory>
#include <string>

namespace oq {

class OqFramePath;

// An RGB image, row-major, y = 0 the top row.
struct FrameImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
};

class OqMethod : public RayCaster {
 public:
  // Creates the GL context (throws std::runtime_error naming every backend tried when none works,
  // InputError for an unknown backend name).
  explicit OqMethod(const OqParams& params = {});
  ~OqMethod() override;
  OqMethod(const OqMethod&) = delete;
  OqMethod& operator=(const OqMethod&) = delete;

  std::string name() const override { return "oq"; }
  void build(const Scene& scene) override;
  std::map<std::string, double> build_info() const override;
  std::map<std::string, std::string> description() const override;

  void trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) override;
  void trace_closest(const RayImage& rays, std::span<Hit> hits, FrameStats& stats) override;
  void trace_occluded(const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) override;

  // The full frame of the thesis: G-buffer, Phong shading, shadow-ray initialisation on the GPU,
  // shadow rays through the pairing, composite (pass_ms "gbuffer", "shading", "ray_init", the
  // four steps, "composite", "readback").
  FrameImage render_frame(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats);

  const OqParams& params() const { return params_; }
  const GlContextInfo& gl_info() const { return context_->info(); }
  const char* clock_name() const { return clock_.clock_name(); }
  const Bvh& bvh() const { return bvh_; }
  // The SPH of the current resolution (nullptr before the first trace).
  const ScreenPatchHierarchy* sph() const { return sph_.get(); }
  // Forgets every ray type's QPH (the next frame starts from the roots).
  void reset_pairing();

 private:
  struct RayType {
    std::unique_ptr<GlPairPasses> passes;
    std::unique_ptr<Pairing> pairing;
  };
  friend class OqFramePath;
  void require_built() const;
  void ensure_resolution(int width, int height);
  RayType& ensure(RayType& t, RaySource source, bool any_hit);
  void cast(RayType& t);  // the four steps
  // Pass times and counters into `stats`; test_counters: the ray-box / ray-triangle counts (only
  // exact when the active rays are known on the CPU).
  void report(RayType& t, FrameStats& stats, bool test_counters = true);

  OqParams params_;
  std::unique_ptr<GlContext> context_;
  PassClock clock_;
  const Scene* scene_ = nullptr;
  Bvh bvh_;
  std::unique_ptr<OqGpuScene> gpu_;
  std::unique_ptr<PairPrograms> programs_;
  std::unique_ptr<ScreenPatchHierarchy> sph_;
  RayType primary_, shadow_, closest_, frame_shadow_;
  std::unique_ptr<OqFramePath> frame_path_;
  double merge_ms_ = 0.0;  // step 1 of the last cast (CPU clock)
};

// 2^-k with 2^k >= 2 * max_distance (so every hit distance maps into [0, 0.5] exactly).
float depth_scale_for(double max_distance);

}  // namespace oq
