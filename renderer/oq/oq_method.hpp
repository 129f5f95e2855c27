#pragma once
// The OQ method as a RayCaster: ray casting inside the OpenGL rasterization pipeline by pairing BVH
// nodes with screen patches through occlusion queries (renderer/oq/pairing/pairing.hpp), on a headless
// GL 4.5 core context. One query-pair hierarchy per ray set (ray type and bounce level, closest or
// any hit: renderer/oq/ray_set.hpp), created on first use and kept across frames while
// temporal_coherence is on (off: each is rebuilt from the roots before every use).
//
// Ray sets: trace_primary casts RaySetKey::camera(); trace_closest / trace_occluded cast the RaySet
// each call names (its type and bounce, closest or any hit: RaySetKey::cast;
// renderer/oq/ray_set_pairings.hpp keeps the pairings). A set's rays go through RayTexturePool's pair for
// (type, bounce parity): ping-pong between bounces. Only live rays take part: patches without a
// castable ray are neither queried nor rendered (Pairing::set_live_patches; the mask comes from
// the summed-area table of the uploaded rays, or from the GPU for rays built there).
//
// Timing (FrameStats, clock from PassClock: "timer_query" on a GPU, "cpu_finish" on llvmpipe):
//   upload          clearing the hit target and, for shadow/closest rays, uploading the RayImage
//                   into the RGBA32F origin/direction textures and finding the live patches
//   merge, render_visible, query, render_new   the four steps of the pairing (merge is CPU work
//                   and always timed with the CPU clock)
//   query_wait      CPU time blocked on unready query results (part of "query")
//   readback        copying the hits back to the CPU
//   cast_ms = merge + render_visible + query + render_new (upload and readback excluded, as the
//   Embree tracers' cast time excludes building their ray packets and storing hits); a frame's
//   is all of its GPU work but the read-back (renderer/oq/cast_time.hpp, the one rule of both).
// Counters: queries, queries_visible, qph_pairs, qph_leaves (after the frame), pairs_rendered,
//   box_tests  ray-box (slab) tests: one per active fragment of every query pass, plus one per
//              active fragment of every render pass (which skips the triangle loop on a miss),
//   tri_tests  ray-triangle tests actually run in the render passes,
//   both counted by the shaders with atomicAdd into an SSBO (OqParams::gpu_counters, the default);
//   without GPU counters they are estimated on the CPU from the patch rectangles (a pixel-aligned
//   rectangle rasterizes exactly its pixels) and a summed-area table of the active rays: box_tests
//   is then still exact, tri_tests = active fragments x node triangles, an upper bound.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/core/shading_params.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/pass_clock.hpp"
#include "renderer/oq/oq_params.hpp"
#include "renderer/oq/passes/gpu_scene.hpp"
#include "renderer/oq/passes/pair_programs.hpp"
#include "renderer/oq/passes/ray_textures.hpp"
#include "renderer/oq/ray_set_pairings.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace oqbench::oq {

class OqFramePath;

class OqMethod : public RayCaster, public FrameRenderer {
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
  // Each casts `set` with its own QPH (created on first use; closest and any hit are separate
  // sets). Throws std::invalid_argument for a negative bounce.
  void trace_closest(RaySet set, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) override;
  void trace_occluded(RaySet set, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) override;

  // The full frame of the thesis: G-buffer, Phong shading, shadow-ray initialisation on the GPU,
  // shadow rays through the pairing, mirror reflections (OqParams::frame_reflections bounces, each
  // with its own QPH and shadow rays), composite (pass_ms "gbuffer", "shading", "ray_init", the
  // four steps, "composite", "readback").
  // `shading`: ambient, background and environment colours, the reflection rays' min_throughput
  // (the same ShadingParams the CPU Whitted tracer shades with).
  RgbImage render_frame(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats,
                        const ShadingParams& shading = {}) override;
  FrameRenderer* frame_renderer() override { return this; }
  bool keeps_state() const override { return true; }  // its QPHs and their re-query random sequence
  // The last render_frame's bounce-0 shadow rays and their occlusion (std::logic_error before one).
  RayImage frame_shadow_rays() const override;
  std::vector<std::uint8_t> frame_shadow_occluded() const override;
  // The optical-properties channel only with "mirror", "transparency" or "ior" in `channels`
  // (without a plan: when the scene has mirrors).
  void plan_gbuffer(const std::vector<GBufferChannel>& channels) override;
  // GPU bytes of its GL objects by pool, live now ("gpu_<pool>_bytes", "gpu_total_bytes") and their
  // peak over the process ("gpu_peak_bytes"); renderer/gl/gpu_memory.hpp.
  std::map<std::string, double> memory_info() const override;
  // The frame path of the last render_frame (nullptr before one), for tests and diagnostics.
  const OqFramePath* frame_path() const { return frame_path_.get(); }

  const OqParams& params() const { return params_; }
  const GlContextInfo& gl_info() const { return context_->info(); }
  const char* clock_name() const { return clock_.clock_name(); }
  const Bvh& bvh() const { return bvh_; }
  // The SPH of the last cast (nullptr before the first trace).
  const ScreenPatchHierarchy* sph() const { return sets_ && sets_->last() ? sets_->last()->sph.get() : nullptr; }
  // Forgets every ray set's QPH (the next frame of each starts from the roots).
  void reset_pairing();

  // Every ray set so far, in key order; the pairing counters of the last cast (pairs_skipped:
  // leaves not queried nor rendered for want of a live ray; not a FrameStats column).
  std::vector<RaySetInfo> ray_sets() const;
  const PairingCounters& last_counters() const;

 private:
  void require_built() const;
  // Every trace and render_frame call: built, its context current, a new GPU-bytes peak.
  void begin_call();
  // The set a RayImage of `set` is cast with.
  static RaySetKey key_of(RaySet set, bool any_hit);
  // Rays of a texture set from the CPU: upload into the pool, live patches from the active table.
  void use_uploaded_rays(CastSet& s, const RayImage& rays);
  // The four steps on the set's rays, then (timed as "readback") read_back(*s.passes), the
  // demotion of stale leaves (RaySetPairings::demote_stale_leaves: primary rays only) and into
  // `stats` the pass times since the last report, the GPU-bytes peak and the set's counters.
  template <typename ReadBack>
  void cast_and_report(CastSet& s, FrameStats& stats, const ReadBack& read_back);

  OqParams params_;
  std::unique_ptr<GlContext> context_;
  PassClock clock_;
  const Scene* scene_ = nullptr;
  Bvh bvh_;
  std::unique_ptr<OqGpuScene> gpu_;
  std::unique_ptr<PairPrograms> programs_;
  RayTexturePool ray_textures_;
  std::unique_ptr<RaySetPairings> sets_;  // created by build()
  std::unique_ptr<OqFramePath> frame_path_;
  std::optional<bool> optical_planned_;  // plan_gbuffer()'s answer; none: from the scene
};

}  // namespace oqbench::oq
