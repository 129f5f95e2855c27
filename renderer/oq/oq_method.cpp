#include "renderer/oq/oq_method.hpp"

#include "renderer/core/stopwatch.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gpu_memory.hpp"
#include "renderer/oq/frame/frame_materials.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/oq/pairing/live_patch_mask.hpp"
#include "renderer/oq/passes/depth_scale.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace oqbench::oq {

namespace {
GlContextOptions context_options(const OqParams& p) {
  GlContextOptions o;
  o.backend = p.gl_backend;
  o.device_index = p.gl_device;
  o.debug = p.gl_debug;
  return o;
}

double farthest_corner(const Bounds& b, const glm::vec3& p) {
  double d = 0.0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 c((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
    d = std::max(d, glm::length(c - glm::dvec3(p)));
  }
  return d;
}
}  // namespace

OqMethod::OqMethod(const OqParams& params)
    : params_(params), context_(std::make_unique<GlContext>(context_options(params))), clock_(context_->info()) {
  programs_ = std::make_unique<PairPrograms>(PairShaderOptions{params_.query_stride, params_.robust_numerics});
}

OqMethod::~OqMethod() {
  // GL objects go while their context is current.
  context_->make_current();
  frame_path_.reset();
  sets_.reset();
  ray_textures_.clear();
  programs_.reset();
  gpu_.reset();
}

void OqMethod::build(const Scene& scene) {
  context_->make_current();
  scene_ = &scene;
  BvhBuildParams bp;
  bp.max_leaf_triangles = params_.max_leaf_triangles;
  bp.bins = params_.bvh_bins;
  frame_path_.reset();
  sets_.reset();
  bvh_ = Bvh::build(scene, bp);
  gpu_ = std::make_unique<OqGpuScene>(scene, bvh_);
  sets_ = std::make_unique<RaySetPairings>(params_, bvh_, *gpu_, *programs_, clock_);
  gl_check("uploading the scene");
}

std::map<std::string, double> OqMethod::build_info() const {
  std::map<std::string, double> info = bvh_.build_info();
  info["oq_gpu_scene_bytes"] = gpu_ ? double(gpu_->bytes()) : 0.0;
  info["oq_sph_depth"] = params_.sph_depth;
  info["oq_min_patch_pixels"] = params_.min_patch_pixels;
  info["oq_requery_probability"] = params_.pairing.requery_probability;
  info["oq_query_batch"] = params_.pairing.query_batch;
  info["oq_temporal_coherence"] = params_.temporal_coherence ? 1.0 : 0.0;
  info["oq_frame_reflections"] = params_.frame_reflections;
  info["oq_seed"] = double(params_.pairing.seed);
  info["oq_gpu_counters"] = params_.gpu_counters ? 1.0 : 0.0;
  info["oq_visibility_threshold"] = double(params_.pairing.visibility_threshold);
  info["oq_query_stride"] = params_.query_stride;
  info["oq_invisible_requery_interval"] = params_.pairing.invisible_requery_interval;
  info["oq_cull_pairs"] = params_.cull_pairs ? 1.0 : 0.0;
  info["oq_clip_footprint"] = params_.clip_footprint ? 1.0 : 0.0;
  info["oq_max_merge_hold"] = params_.pairing.max_merge_hold;
  info["oq_demote_stale_leaves"] = params_.demote_stale_leaves ? 1.0 : 0.0;
  info["oq_early_out_rounds"] = params_.early_out_rounds;
  info["oq_query_wave"] = params_.pairing.query_wave;
  info["oq_batched_queries"] = params_.batched_queries ? 1.0 : 0.0;
  info["oq_certain_visibility"] = params_.certain_visibility ? 1.0 : 0.0;
  info["oq_robust_numerics"] = params_.robust_numerics ? 1.0 : 0.0;
  return info;
}

std::map<std::string, std::string> OqMethod::description() const {
  auto d = gl_description(context_->info());
  d.merge(std::map<std::string, std::string>{{"oq_clock", clock_.clock_name()},
                                             {"oq_split", std::string(split_criterion_name(params_.pairing.split))},
                                             {"oq_temporal_coherence", params_.temporal_coherence ? "true" : "false"},
                                             {"oq_frame_surface", frame_surface_name(params_.frame_surface)},
                                             {"oq_frame_depth", frame_depth_name(params_.frame_depth)}});
  return d;
}

void OqMethod::reset_pairing() {
  if (sets_) sets_->reset_pairing();
}

std::vector<RaySetInfo> OqMethod::ray_sets() const { return sets_ ? sets_->infos() : std::vector<RaySetInfo>{}; }

const PairingCounters& OqMethod::last_counters() const {
  static const PairingCounters none{};
  return sets_ && sets_->last() ? sets_->last()->pairing->counters() : none;
}

RaySetKey OqMethod::key_of(RaySet set, bool any_hit) {
  if (set.bounce < 0 || set.sample < 0)
    throw std::invalid_argument(fmt::format("OqMethod: bounce {} or sample {} of the {} rays is negative", set.bounce,
                                            set.sample, ray_type_name(set.type)));
  return RaySetKey::cast(set, any_hit);
}

void OqMethod::begin_call() {
  require_built();
  context_->make_current();
  reset_gpu_peak();  // FrameStats::gpu_peak_bytes is this call's
}

void OqMethod::require_built() const {
  if (!gpu_) throw std::logic_error("OqMethod: build() a scene before tracing");
}

void OqMethod::use_uploaded_rays(CastSet& s, const RayImage& rays) {
  RayTextures& tex = ray_textures_.get(s.key.type, s.key.bounce);
  tex.upload(rays);
  s.passes->use_ray_textures(tex.origin(), tex.direction(), &rays);
  sets_->set_live_patches(s, live_patch_mask(*s.sph, s.passes->active()));
  if (params_.cull_pairs) sets_->set_patch_bounds(s, PatchRayBounds::from_rays(*s.sph, rays));
}

template <typename ReadBack>
void OqMethod::cast_and_report(CastSet& s, FrameStats& stats, const ReadBack& read_back) {
  sets_->cast(s);
  {
    auto sc = clock_.scope("readback");
    read_back(*s.passes);
  }
  sets_->demote_stale_leaves(s);
  stats.gpu_peak_bytes = std::int64_t(gpu_bytes().peak);
  sets_->report_times(stats, CastRow::Rays);
  sets_->add_counters(s, stats, true);
}

void OqMethod::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  begin_call();
  if (hits.size() != std::size_t(camera.width()) * std::size_t(camera.height()))
    throw std::invalid_argument("OqMethod::trace_primary: hits must hold width * height entries");
  CastSet& s = sets_->ensure(RaySetKey::camera(), camera.width(), camera.height());
  {
    auto sc = clock_.scope("upload");
    s.passes->set_camera(camera);
    s.passes->set_depth_scale(depth_scale_for(farthest_corner(scene_->bounds(), camera.origin())));
    s.passes->clear_target();
    sets_->set_live_patches(s, {});  // every camera ray is live
    if (params_.cull_pairs) sets_->set_patch_bounds(s, PatchRayBounds::from_camera(*s.sph, camera));
  }
  cast_and_report(s, stats, [&](GlPairPasses& passes) { passes.read_hits(hits); });
}

void OqMethod::trace_closest(RaySet set, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) {
  begin_call();
  if (hits.size() != rays.rays.size())
    throw std::invalid_argument("OqMethod::trace_closest: hits must hold one entry per ray");
  CastSet& s = sets_->ensure(key_of(set, false), rays.width, rays.height);
  // The largest distance a hit can have, in units of each ray's direction.
  const Bounds b = scene_->bounds();
  double max_t = 0.0;
  for (const Ray& r : rays.rays) {
    if (!ray_is_castable(r)) continue;
    const double reach = farthest_corner(b, r.org) / glm::length(glm::dvec3(r.dir));
    max_t = std::max(max_t, std::min(reach, double(r.tfar)));
  }
  {
    auto sc = clock_.scope("upload");
    use_uploaded_rays(s, rays);
    s.passes->set_depth_scale(depth_scale_for(max_t));
    s.passes->clear_target();
  }
  cast_and_report(s, stats, [&](GlPairPasses& passes) { passes.read_hits(hits); });
}

void OqMethod::trace_occluded(RaySet set, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) {
  begin_call();
  if (occluded.size() != rays.rays.size())
    throw std::invalid_argument("OqMethod::trace_occluded: occluded must hold one entry per ray");
  CastSet& s = sets_->ensure(key_of(set, true), rays.width, rays.height);
  {
    auto sc = clock_.scope("upload");
    use_uploaded_rays(s, rays);
    s.passes->clear_target();
  }
  cast_and_report(s, stats, [&](GlPairPasses& passes) { passes.read_occluded(occluded); });  // any hit: no demotion
}

RgbImage OqMethod::render_frame(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats,
                                const ShadingParams& shading) {
  begin_call();
  if (frame_path_ && (frame_path_->width() != camera.width() || frame_path_->height() != camera.height()))
    frame_path_.reset();
  if (!frame_path_) {
    const GpuPoolScope pool(GpuPool::frame);
    const bool optical = optical_planned_ ? *optical_planned_ : scene_has_mirrors(*scene_);
    frame_path_ = std::make_unique<OqFramePath>(params_, *scene_, *sets_, camera.width(), camera.height(), optical);
  }
  RgbImage image = frame_path_->render(camera, light, stats, shading);
  stats.gpu_peak_bytes = std::int64_t(gpu_bytes().peak);
  return image;
}

void OqMethod::plan_gbuffer(const std::vector<GBufferChannel>& channels) {
  bool optical = false;
  for (GBufferChannel c : channels)
    optical = optical || c == GBufferChannel::mirror || c == GBufferChannel::transparency || c == GBufferChannel::ior;
  if (optical_planned_ != optical) frame_path_.reset();
  optical_planned_ = optical;
}

std::map<std::string, double> OqMethod::memory_info() const {
  const GpuBytes b = gpu_bytes();
  std::map<std::string, double> m;
  for (std::size_t p = 0; p < kGpuPools; ++p)
    if (GpuPool(p) != GpuPool::kernels)  // another method's (gpu_memory.hpp)
      m[std::string("gpu_") + gpu_pool_name(GpuPool(p)) + "_bytes"] = double(b.live[p]);
  m["gpu_total_bytes"] = double(b.total);
  m["gpu_peak_bytes"] = double(b.peak_ever);
  return m;
}

RayImage OqMethod::frame_shadow_rays() const {
  if (!frame_path_) throw std::logic_error("OqMethod::frame_shadow_rays: no frame rendered yet");
  return frame_path_->read_shadow_rays(0);
}

std::vector<std::uint8_t> OqMethod::frame_shadow_occluded() const {
  if (!frame_path_) throw std::logic_error("OqMethod::frame_shadow_occluded: no frame rendered yet");
  return frame_path_->read_shadow_occluded(0);
}

}  // namespace oqbench::oq
