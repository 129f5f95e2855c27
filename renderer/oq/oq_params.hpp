#pragma once
// Parameters of the OQ method (config tables [oq] and [gl], parsed by bench/oq_config.hpp).
#include "renderer/gl/gl_debug.hpp"
#include "renderer/oq/pairing/pairing_options.hpp"

#include <cstdint>
#include <string>

namespace oqbench::oq {

// Where the frame path (render_frame) takes the surface at each pixel from (frame_common.glsl):
//   Exact    the camera ray intersected with the triangle it hits first among those the G-buffer
//            rasterized at and around the pixel (ids, resolved by a visibility pass):
//            the CPU's surface point, so the GPU-built shadow rays are make_shadow_rays' (default);
//   GBuffer  the thesis: the position reconstructed from the 24-bit depth, normal and colours
//            from the G-buffer's channels (approximate: see docs, "frame path").
enum class FrameSurface { Exact, GBuffer };
// Its config and run.json spelling: "exact" | "gbuffer".
inline const char* frame_surface_name(FrameSurface f) { return f == FrameSurface::Exact ? "exact" : "gbuffer"; }

// The frame path's G-buffer depth format: Auto is the exact default (a 32-bit float depth with
// reversed Z for the exact surface, the thesis's 24-bit depth for the G-buffer surface); the others
// are approximations for the exact surface (fewer bits decide which triangle the rasterizer keeps
// where two surfaces are close) and, for the G-buffer surface, the precision of its reconstructed
// positions and so of its GPU-built shadow rays. Config spelling: "auto" | "depth32f" | "depth24" |
// "depth16".
enum class FrameDepth { Auto, Depth32F, Depth24, Depth16 };
inline const char* frame_depth_name(FrameDepth d) {
  switch (d) {
    case FrameDepth::Depth32F: return "depth32f";
    case FrameDepth::Depth24: return "depth24";
    case FrameDepth::Depth16: return "depth16";
    default: return "auto";
  }
}

struct OqParams {
  // BVH (thesis sweep: 4..64 triangles per leaf).
  int max_leaf_triangles = 16;
  int bvh_bins = 32;
  // SPH: maximum depth (thesis sweep: 3..6) and minimum patch size (0 = depth only).
  int sph_depth = 4;
  int min_patch_pixels = 0;
  // QPH: the pairing's own parameters (split criterion, re-query probability, query batch and
  // seed, the merge hysteresis and query waves, the approximate visibility threshold and invisible
  // re-query interval; renderer/oq/pairing/pairing_options.hpp), with the OQ method's default of
  // query waves of 64 pairs, and whether the QPH is kept from frame to frame.
  PairingOptions pairing{.query_wave = 64};
  bool temporal_coherence = true;
  // Levers (exact; each a switch so that a sweep shows what it does): cull_pairs tests each pair's
  // box against the bounds of its patch's rays on the CPU before querying or rendering it
  // (PatchRayBounds; rays known on the CPU only, not the frame path's GPU-built rays).
  bool cull_pairs = true;
  // clip_footprint: camera rays draw each pair over its patch clipped to the pixels its box can
  // cover (the box's corners projected, padded by a pixel; GlPairPasses::set_clip_footprint), not
  // the whole patch: the pixels left out are those whose rays miss the box.
  bool clip_footprint = true;
  // demote_stale_leaves: a visible leaf without a hit of its own becomes invisible after the frame
  // (Pairing::demote_leaves_without_hits).
  bool demote_stale_leaves = true;
  // early_out_rounds: render passes in this many front-to-back rounds, each reading the hits of
  // the rounds before it (a depth snapshot), so that fragments whose box starts behind their ray's
  // closest hit so far skip the triangles, any-hit rays already occluded skip everything, and the
  // queries of step 3 skip fragments behind step 2's hits before their slab test
  // (GlPairPasses::set_early_out_rounds). 0: the thesis's passes (no snapshot).
  int early_out_rounds = 64;
  // batched_queries: each batch of pair tests is one instanced draw counting every pair's samples
  // into an SSBO instead of one occlusion query per pair (GlPairPasses::set_batched_queries).
  bool batched_queries = true;
  // certain_visibility: step 3 takes a pair of camera rays as visible without a query where one of
  // its rays surely meets its box in a pixel nothing was rendered in yet this frame
  // (GlPairPasses::certainly_visible; only with pairing.visibility_threshold = 0).
  bool certain_visibility = true;
  // Approximations of the pair passes, each measured for what it costs (docs/oq-method.md,
  // "Approximate settings"; the pairing's own are in `pairing`); the defaults are exact. Query
  // passes test every query_stride-th ray in x and y; robust_numerics = false gives the pair
  // passes plain float slab and triangle tests.
  int query_stride = 1;
  bool robust_numerics = true;
  // Count ray-box and ray-triangle tests in the shaders with atomics (exact); false: estimate
  // them on the CPU from the patch rectangles (see OqMethod) and leave the shaders without atomics.
  bool gpu_counters = true;
  // Frame path (render_frame): mirror reflection bounces cast through the pairing, each with its
  // own QPH and shadow rays (0 = none: the thesis's frame of primary visibility and shadows).
  // Only scenes with a mirror material get them.
  int frame_reflections = 0;
  FrameSurface frame_surface = FrameSurface::Exact;
  FrameDepth frame_depth = FrameDepth::Auto;
  // GL context: backend "auto" | "egl" | "egl-device" | "osmesa", the EGL device index, and
  // whether to create a debug context (KHR_debug callback aborting on GL errors; default: in
  // debug builds).
  std::string gl_backend = "auto";
  int gl_device = 0;
  bool gl_debug = gl_debug_build();
};

}  // namespace oqbench::oq
