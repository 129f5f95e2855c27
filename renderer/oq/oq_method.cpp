#include "renderer/oq/oq_method.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/oq/frame_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace oq {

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

float depth_scale_for(double max_distance) {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance)) return 1.f;
  int e = 0;
  std::frexp(2.0 * max_distance, &e);  // 2 * max_distance < 2^e
  e = std::clamp(e, -120, 120);
  return std::ldexp(1.f, -e);
}

OqMethod::OqMethod(const OqParams& params)
    : params_(params),
      context_(std::make_unique<GlContext>(context_options(params))),
      clock_(context_->info()) {
  programs_ = std::make_unique<PairPrograms>();
}

OqMethod::~OqMethod() {
  // GL objects go while their context is current.
  context_->make_current();
  frame_path_.reset();
  primary_ = {};
  shadow_ = {};
  closest_ = {};
  frame_shadow_ = {};
  programs_.reset();
  gpu_.reset();
}

void OqMethod::build(const Scene& scene) {
  context_->make_current();
  scene_ = &scene;
  BvhBuildParams bp;
  bp.max_leaf_triangles = params_.max_leaf_triangles;
  bp.bins = params_.bvh_bins;
  reset_pairing();
  primary_ = {};
  shadow_ = {};
  closest_ = {};
  frame_shadow_ = {};
  frame_path_.reset();
  bvh_ = Bvh::build(scene, bp);
  gpu_ = std::make_unique<OqGpuScene>(scene, bvh_);
  gl_check("uploading the scene");
}

std::map<std::string, double> OqMethod::build_info() const {
  std::map<std::string, double> info = bvh_.build_info();
  info["oq_gpu_scene_bytes"] = gpu_ ? double(gpu_->bytes()) : 0.0;
  info["oq_sph_depth"] = params_.sph_depth;
  info["oq_min_patch_pixels"] = params_.min_patch_pixels;
  info["oq_requery_probability"] = params_.requery_probability;
  info["oq_query_batch"] = params_.query_batch;
  info["oq_temporal_coherence"] = params_.temporal_coherence ? 1.0 : 0.0;
  return info;
}

std::map<std::string, std::string> OqMethod::description() const {
  const GlContextInfo& i = context_->info();
  return {{"gl_backend", i.backend},
          {"gl_device", i.device},
          {"gl_vendor", i.vendor},
          {"gl_renderer", i.renderer},
          {"gl_version", i.version},
          {"gl_glsl_version", i.glsl_version},
          {"gl_software", i.software ? "true" : "false"},
          {"gl_debug", i.debug ? "true" : "false"},
          {"oq_clock", clock_.clock_name()},
          {"oq_split", std::string(split_criterion_name(params_.split))},
          {"oq_temporal_coherence", params_.temporal_coherence ? "true" : "false"}};
}

void OqMethod::reset_pairing() {
  for (RayType* t : {&primary_, &shadow_, &closest_, &frame_shadow_})
    if (t->pairing) t->pairing->reset();
}

void OqMethod::require_built() const {
  if (!gpu_) throw std::logic_error("OqMethod: build() a scene before tracing");
}

void OqMethod::ensure_resolution(int width, int height) {
  if (sph_ && sph_->width() == width && sph_->height() == height) return;
  primary_ = {};
  shadow_ = {};
  closest_ = {};
  frame_shadow_ = {};
  frame_path_.reset();
  sph_ = std::make_unique<ScreenPatchHierarchy>(width, height, params_.sph_depth, params_.min_patch_pixels);
}

OqMethod::RayType& OqMethod::ensure(RayType& t, RaySource source, bool any_hit) {
  if (t.passes) return t;
  t.passes = std::make_unique<GlPairPasses>(*gpu_, bvh_, *sph_, programs_->get(source, any_hit, params_.gpu_counters),
                                            source, any_hit, params_.gpu_counters);
  PairingOptions o;
  o.split = params_.split;
  o.requery_probability = params_.requery_probability;
  o.query_batch = params_.query_batch;
  o.seed = params_.seed;
  t.pairing = std::make_unique<Pairing>(std::span<const BvhNode>(bvh_.nodes()), *sph_, o);
  return t;
}

void OqMethod::cast(RayType& t) {
  Pairing& p = *t.pairing;
  t.passes->reset_counters();
  {
    // CPU work only: timed on the CPU (a GPU timer would see nothing of it).
    const auto t0 = std::chrono::steady_clock::now();
    p.begin_frame(params_.temporal_coherence);
    p.merge_previously_invisible_pairs();
    merge_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  {
    auto s = clock_.scope("render_visible");
    p.render_previously_visible_pairs(*t.passes);
  }
  {
    auto s = clock_.scope("query");
    p.recursive_pairing(*t.passes);
  }
  {
    auto s = clock_.scope("render_new");
    p.render_newly_visible_pairs(*t.passes);
  }
}

void OqMethod::report(RayType& t, FrameStats& stats, bool test_counters) {
  clock_.report(stats);
  stats.pass_ms["merge"] += merge_ms_;
  const PairingCounters& k = t.pairing->counters();
  stats.pass_ms["query_wait"] += k.query_wait_ms;
  stats.cast_ms = stats.pass_ms["merge"] + stats.pass_ms["render_visible"] + stats.pass_ms["query"] +
                  stats.pass_ms["render_new"];
  stats.add("queries", k.queries);
  stats.add("queries_visible", k.queries_visible);
  stats.add("pairs_rendered", k.pairs_rendered);
  stats.add("qph_pairs", t.pairing->qph().pair_count());
  stats.add("qph_leaves", t.pairing->qph().leaf_count());
  if (!test_counters) return;
  t.passes->read_counters();
  stats.add("box_tests", t.passes->box_tests());
  stats.add("tri_tests", t.passes->tri_tests());
}

void OqMethod::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  require_built();
  context_->make_current();
  if (hits.size() != std::size_t(camera.width()) * std::size_t(camera.height()))
    throw std::invalid_argument("OqMethod::trace_primary: hits must hold width * height entries");
  ensure_resolution(camera.width(), camera.height());
  RayType& t = ensure(primary_, RaySource::Camera, false);
  {
    auto s = clock_.scope("upload");
    t.passes->set_camera(camera);
    t.passes->set_depth_scale(depth_scale_for(farthest_corner(scene_->bounds(), camera.origin())));
    t.passes->clear_target();
  }
  cast(t);
  {
    auto s = clock_.scope("readback");
    t.passes->read_hits(hits);
  }
  report(t, stats);
}

void OqMethod::trace_closest(const RayImage& rays, std::span<Hit> hits, FrameStats& stats) {
  require_built();
  context_->make_current();
  if (hits.size() != rays.rays.size())
    throw std::invalid_argument("OqMethod::trace_closest: hits must hold one entry per ray");
  ensure_resolution(rays.width, rays.height);
  RayType& t = ensure(closest_, RaySource::Textures, false);
  // The largest distance a hit can have, in units of each ray's direction.
  const Bounds b = scene_->bounds();
  double max_t = 0.0;
  for (const Ray& r : rays.rays) {
    if (!ray_is_castable(r)) continue;
    const double reach = farthest_corner(b, r.org) / glm::length(glm::dvec3(r.dir));
    max_t = std::max(max_t, std::min(reach, double(r.tfar)));
  }
  {
    auto s = clock_.scope("upload");
    t.passes->upload_rays(rays);
    t.passes->set_depth_scale(depth_scale_for(max_t));
    t.passes->clear_target();
  }
  cast(t);
  {
    auto s = clock_.scope("readback");
    t.passes->read_hits(hits);
  }
  report(t, stats);
}

void OqMethod::trace_occluded(const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_built();
  context_->make_current();
  if (occluded.size() != rays.rays.size())
    throw std::invalid_argument("OqMethod::trace_occluded: occluded must hold one entry per ray");
  ensure_resolution(rays.width, rays.height);
  RayType& t = ensure(shadow_, RaySource::Textures, true);
  {
    auto s = clock_.scope("upload");
    t.passes->upload_rays(rays);
    t.passes->clear_target();
  }
  cast(t);
  {
    auto s = clock_.scope("readback");
    t.passes->read_occluded(occluded);
  }
  report(t, stats);
}

FrameImage OqMethod::render_frame(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats) {
  require_built();
  context_->make_current();
  ensure_resolution(camera.width(), camera.height());
  if (!frame_path_) frame_path_ = std::make_unique<OqFramePath>(*this);
  return frame_path_->render(camera, light, stats);
}

}  // namespace oq
