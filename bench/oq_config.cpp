#include "bench/oq_config.hpp"

#include "renderer/gl/gl_context.hpp"
#include "renderer/oq/oq_method.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

namespace oqbench {

oq::OqParams parse_oq_config(ConfigTable* oq_table, ConfigTable* gl) {
  oq::OqParams p;
  if (oq_table) {
    p.max_leaf_triangles = int(oq_table->get_int("max_leaf_triangles", p.max_leaf_triangles, 1, 1 << 24));
    p.bvh_bins = int(oq_table->get_int("bvh_bins", p.bvh_bins, 2, 1024));
    p.sph_depth = int(oq_table->get_int("sph_depth", p.sph_depth, 0, oq::ScreenPatchHierarchy::kMaxDepth));
    p.min_patch_pixels = int(oq_table->get_int("min_patch_pixels", p.min_patch_pixels, 0, 1 << 24));
    const std::string split = oq_table->get_choice("split", std::string(oq::split_criterion_name(p.pairing.split)),
                                                   {"relative_area", "first_sph"});
    p.pairing.split = *oq::parse_split_criterion(split);
    p.temporal_coherence = oq_table->get_bool("temporal_coherence", p.temporal_coherence);
    p.cull_pairs = oq_table->get_bool("cull_pairs", p.cull_pairs);
    p.clip_footprint = oq_table->get_bool("clip_footprint", p.clip_footprint);
    p.demote_stale_leaves = oq_table->get_bool("demote_stale_leaves", p.demote_stale_leaves);
    p.pairing.max_merge_hold = int(oq_table->get_int("max_merge_hold", p.pairing.max_merge_hold, 0, 1 << 16));
    p.early_out_rounds = int(oq_table->get_int("early_out_rounds", p.early_out_rounds, 0, 64));
    p.pairing.query_wave = int(oq_table->get_int("query_wave", p.pairing.query_wave, 0, 1 << 20));
    p.batched_queries = oq_table->get_bool("batched_queries", p.batched_queries);
    p.certain_visibility = oq_table->get_bool("certain_visibility", p.certain_visibility);
    p.pairing.requery_probability = oq_table->get_double("requery_probability", p.pairing.requery_probability);
    if (p.pairing.requery_probability < 0.0 || p.pairing.requery_probability > 1.0)
      oq_table->fail("requery_probability", "must be within [0, 1]");
    p.pairing.query_batch = int(oq_table->get_int("query_batch", p.pairing.query_batch, 1, 1 << 16));
    p.pairing.seed = std::uint64_t(oq_table->get_int("seed", 1, 0, (1LL << 62)));
    p.gpu_counters = oq_table->get_bool("gpu_counters", p.gpu_counters);
    p.frame_reflections = int(oq_table->get_int("frame_reflections", p.frame_reflections, 0, 16));
    p.pairing.visibility_threshold = std::uint64_t(
        oq_table->get_int("visibility_threshold", (long long)p.pairing.visibility_threshold, 0, 1LL << 40));
    p.query_stride = int(oq_table->get_int("query_stride", p.query_stride, 1, 64));
    p.pairing.invisible_requery_interval =
        int(oq_table->get_int("invisible_requery_interval", p.pairing.invisible_requery_interval, 1, 1 << 16));
    p.robust_numerics = oq_table->get_bool("robust_numerics", p.robust_numerics);
    const std::string depth = oq_table->get_choice("frame_depth", oq::frame_depth_name(p.frame_depth),
                                                   {"auto", "depth32f", "depth24", "depth16"});
    for (oq::FrameDepth d :
         {oq::FrameDepth::Auto, oq::FrameDepth::Depth32F, oq::FrameDepth::Depth24, oq::FrameDepth::Depth16})
      if (depth == oq::frame_depth_name(d)) p.frame_depth = d;
    const std::string surface = oq_table->get_choice(
        "frame_surface", oq::frame_surface_name(p.frame_surface),
        {oq::frame_surface_name(oq::FrameSurface::Exact), oq::frame_surface_name(oq::FrameSurface::GBuffer)});
    p.frame_surface = surface == oq::frame_surface_name(oq::FrameSurface::Exact) ? oq::FrameSurface::Exact
                                                                                 : oq::FrameSurface::GBuffer;
    oq_table->finish();
  }
  if (gl) {
    p.gl_backend = gl->get_choice("backend", p.gl_backend, gl_backend_names());
    p.gl_device = int(gl->get_int("device", p.gl_device, 0, 255));
    p.gl_debug = gl->get_bool("debug", p.gl_debug);
    gl->finish();
  }
  return p;
}

std::unique_ptr<RayCaster> make_oq_method(const oq::OqParams& params) { return std::make_unique<oq::OqMethod>(params); }

}  // namespace oqbench
