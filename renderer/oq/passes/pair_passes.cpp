#include "renderer/oq/passes/pair_passes.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_readback.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oqbench::oq {

GlPairPasses::GlPairPasses(const OqGpuScene& gpu, const Bvh& bvh, const ScreenPatchHierarchy& sph,
                           const PairProgramPair& programs, RaySource source, bool any_hit, bool gpu_counters)
    : gpu_(gpu),
      bvh_(bvh),
      sph_(sph),
      programs_(programs),
      source_(source),
      any_hit_(any_hit),
      width_(sph.width()),
      height_(sph.height()),
      hit_(sph.width(), sph.height(), TextureFormat::RGBA32UI),
      depth_(sph.width(), sph.height(), TextureFormat::Depth32F) {
  fbo_.attach_color(0, hit_);
  fbo_.attach_depth(depth_);
  fbo_.check_complete();
  using namespace pair_layout;
  glVertexArrayAttribIFormat(vao_.id(), ITEM_RECT_LOCATION, 4, GL_INT, offsetof(PairItem, x0));
  glVertexArrayAttribIFormat(vao_.id(), ITEM_NODE_LOCATION, 1, GL_UNSIGNED_INT, offsetof(PairItem, node));
  glVertexArrayAttribIFormat(vao_.id(), ITEM_NEAR_LOCATION, 1, GL_UNSIGNED_INT, offsetof(PairItem, near_bits));
  for (const GLuint a : {ITEM_RECT_LOCATION, ITEM_NODE_LOCATION, ITEM_NEAR_LOCATION}) {
    glVertexArrayAttribBinding(vao_.id(), a, 0);
    glEnableVertexArrayAttrib(vao_.id(), a);
  }
  glVertexArrayBindingDivisor(vao_.id(), 0, 1);
  items_.set_label("pair items");
  items_.allocate(sizeof(PairItem) * 256, nullptr, GL_STREAM_DRAW);
  glVertexArrayVertexBuffer(vao_.id(), 0, items_.id(), 0, sizeof(PairItem));
  active_.set_all_active(width_, height_);
  gpu_counters_ = gpu_counters;
  counters_.set_label("pair pass counters");
  if (gpu_counters_) counters_.allocate(pair_layout::COUNTER_WORDS * sizeof(std::uint32_t), nullptr, GL_DYNAMIC_READ);
  reset_counters();
}

GlPairPasses::~GlPairPasses() = default;

void GlPairPasses::set_camera(const PinholeCamera& camera) {
  if (source_ != RaySource::Camera) throw std::logic_error("GlPairPasses: camera rays on a texture pass");
  if (camera.width() != width_ || camera.height() != height_)
    throw std::logic_error("GlPairPasses: camera resolution differs from the target");
  camera_ = camera;
  to_camera_ = glm::inverse(glm::dmat3(camera.forward_d(), camera.du_d(), camera.dv_d()));
  active_.set_all_active(width_, height_);
}

void GlPairPasses::use_ray_textures(const GlTexture2D& origin, const GlTexture2D& direction, const RayImage* rays) {
  if (source_ != RaySource::Textures) throw std::logic_error("GlPairPasses: ray textures on a camera pass");
  if (origin.width() < width_ || origin.height() < height_ || direction.width() < width_ ||
      direction.height() < height_)
    throw std::logic_error("GlPairPasses: ray textures smaller than the target");
  if (rays && (rays->width != width_ || rays->height != height_))
    throw std::invalid_argument("GlPairPasses: ray image size differs from the target");
  rays_org_ = &origin;
  rays_dir_ = &direction;
  if (rays)
    active_.set_from_rays(*rays);
  else
    active_.set_all_active(width_, height_);  // unknown on the CPU: counters are upper bounds
}

void GlPairPasses::set_depth_scale(float scale) { depth_scale_ = scale; }

void GlPairPasses::clear_target() {
  fbo_.clear_color(0, glm::uvec4(kNoHit, 0u, 0u, 0u));
  fbo_.clear_depth(1.f);
  written_.assign(certain_ ? std::size_t(width_) * std::size_t(height_) : 0, 0);
  if (snapshot_kept()) snapshot_fbo_.clear_depth(1.f);
}

float GlPairPasses::near_bound(std::int32_t node) const {
  if (source_ != RaySource::Camera || !camera_) return 0.f;
  // The distance from the eye to the box, less twice the shaders' box padding (1e-6 of the largest
  // coordinate) and a relative 1e-5 for the rounding of their slab entries and ray directions.
  const BvhNode& n = bvh_.node(std::size_t(node));
  const glm::dvec3 lo(n.lo), hi(n.hi), eye(camera_->origin());
  const glm::dvec3 d = glm::max(glm::max(lo - eye, eye - hi), glm::dvec3(0.0));
  const glm::dvec3 m = glm::max(glm::max(glm::abs(lo), glm::abs(hi)), glm::abs(eye));
  const double pad = 1e-6 * std::max({m.x, m.y, m.z});
  const double near = (std::sqrt(glm::dot(d, d)) - 4.0 * pad) * (1.0 - 1e-5);
  return near > 0.0 ? std::nextafter(float(near), 0.f) : 0.f;
}

ScreenPatch GlPairPasses::footprint(const PairRef& p) const {
  ScreenPatch s = sph_.patch(std::size_t(p.patch));
  if (!clip_footprint_ || source_ != RaySource::Camera || !camera_ || query_stride_ != 1) return s;
  // A point q is seen through the image point (sx, sy) (PinholeCamera: the ray eye + t (w + sx du
  // + sy dv)) where q - eye = t w + (t sx) du + (t sy) dv (to_camera_): solved for each corner.
  const BvhNode& n = bvh_.node(std::size_t(p.node));
  const glm::dvec3 eye(camera_->origin());
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 c((k & 1) ? n.hi.x : n.lo.x, (k & 2) ? n.hi.y : n.lo.y, (k & 4) ? n.hi.z : n.lo.z);
    const glm::dvec3 a = to_camera_ * (c - eye);
    if (!(a.x > 1e-9 * glm::length(c - eye))) return s;  // a corner not in front of the eye
    // As pixel indices (the pixel whose centre it is): sx = x + 0.5 - W/2, sy = H/2 - y - 0.5.
    const double x = a.y / a.x + 0.5 * width_ - 0.5, y = 0.5 * height_ - a.z / a.x - 0.5;
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
  // The box's projection lies within the corners' bounds, so the pixels that see it are
  // ceil(x_lo) .. floor(x_hi) (and so in y); one more on each side covers the float directions and
  // the shaders' padded box, which are far closer than a pixel. A tighter footprint fails
  // tests/oq/oq_footprint_test.cpp.
  const auto clamp = [](double v, int lo, int hi) { return int(std::clamp(v, double(lo), double(hi))); };
  s.x0 = std::max(s.x0, clamp(std::ceil(x_lo) - 1.0, s.x0, s.x1));
  s.x1 = std::min(s.x1, clamp(std::floor(x_hi) + 2.0, s.x0, s.x1));
  s.y0 = std::max(s.y0, clamp(std::ceil(y_lo) - 1.0, s.y0, s.y1));
  s.y1 = std::min(s.y1, clamp(std::floor(y_hi) + 2.0, s.y0, s.y1));
  if (s.x1 < s.x0) s.x1 = s.x0;
  if (s.y1 < s.y0) s.y1 = s.y0;
  return s;
}

ScreenPatch GlPairPasses::drawn_over(const PairItem& item) { return ScreenPatch{item.x0, item.y0, item.x1, item.y1}; }

PairItem GlPairPasses::item(const PairRef& p) const {
  const ScreenPatch s = footprint(p);
  return PairItem{s.x0,  s.y0, s.x1, s.y1, std::uint32_t(p.node), std::bit_cast<std::uint32_t>(near_bound(p.node)),
                  {0, 0}};
}

void GlPairPasses::bind_common(const GlShaderProgram& program) {
  program.use();
  // The programs are shared by every set of their variant (other sizes, scales, cameras): this
  // set's uniforms go in before each of its passes.
  program.set("u_size", glm::ivec2(width_, height_));
  program.set("u_depth_scale", depth_scale_);
  program.set("u_early_out", early_out_rounds_ > 0 ? 1 : 0);
  program.set("u_snapshot", snapshot_kept() ? 1 : 0);
  if (snapshot_kept()) snapshot_.bind_unit(pair_layout::SNAPSHOT_UNIT);
  if (source_ == RaySource::Camera) {
    if (!camera_) throw std::logic_error("GlPairPasses: a camera pass before set_camera");
    program.set("u_cam_org", camera_->origin());
    program.set("u_cam_w", camera_->forward());
    program.set("u_cam_du", camera_->du());
    program.set("u_cam_dv", camera_->dv());
  }
  gpu_.bind();
  if (gpu_counters_) counters_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::COUNTER_BINDING);
  if (source_ == RaySource::Textures) {
    if (!rays_org_ || !rays_dir_) throw std::logic_error("GlPairPasses: no rays for a texture pass");
    rays_org_->bind_unit(pair_layout::RAY_ORG_UNIT);
    rays_dir_->bind_unit(pair_layout::RAY_DIR_UNIT);
  }
  vao_.bind();
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glEnable(GL_DEPTH_TEST);
}

void GlPairPasses::set_early_out_rounds(int rounds) {
  early_out_rounds_ = std::max(rounds, 0);
  ensure_snapshot();
}

void GlPairPasses::set_batched_queries(bool batched) {
  batched_ = batched;
  ensure_snapshot();
}

void GlPairPasses::ensure_snapshot() {
  if (!snapshot_kept() || snapshot_) return;
  snapshot_ = GlTexture2D(width_, height_, TextureFormat::Depth32F, "early-out depth snapshot");
  snapshot_fbo_.attach_depth(snapshot_);
  snapshot_fbo_.check_complete();
  snapshot_fbo_.clear_depth(1.f);
}

void GlPairPasses::upload_items(std::span<const PairItem> items) {
  // Fresh storage each time (orphaning): earlier draws may still read the old contents.
  items_.allocate(items.size() * sizeof(PairItem), items.data(), GL_STREAM_DRAW);
}

void GlPairPasses::render_pairs(std::span<const PairRef> pairs) {
  if (pairs.empty()) return;
  render_items_.clear();
  for (const PairRef& p : pairs) {
    render_items_.push_back(item(p));
    if (!written_.empty()) {
      const ScreenPatch& s = sph_.patch(std::size_t(p.patch));
      for (int y = s.y0; y < s.y1; ++y)
        std::fill_n(written_.begin() + std::ptrdiff_t(std::size_t(y) * std::size_t(width_) + std::size_t(s.x0)),
                    s.x1 - s.x0, std::uint8_t(1));
    }
    if (gpu_counters_) continue;
    const std::uint64_t active = active_.count(drawn_over(render_items_.back()));
    box_tests_ += active;
    tri_tests_ += active * bvh_.node(std::size_t(p.node)).count();
  }
  if (early_out_rounds_ == 0) {
    draw_render_items(render_items_);
    if (batched_) snapshot_depth();  // the batched queries' depth test reads it
    return;
  }
  // Nearest boxes first (stable: texture rays, whose bounds are all 0, keep their order).
  std::stable_sort(render_items_.begin(), render_items_.end(), [](const PairItem& a, const PairItem& b) {
    return std::bit_cast<float>(a.near_bits) < std::bit_cast<float>(b.near_bits);
  });
  const std::size_t n = render_items_.size();
  // At most early_out_rounds_ rounds of at least kMinRoundPairs pairs (each round costs a draw and a
  // full-target depth copy).
  constexpr std::size_t kMinRoundPairs = 32;
  const std::size_t rounds =
      std::clamp((n + kMinRoundPairs - 1) / kMinRoundPairs, std::size_t(1), std::size_t(early_out_rounds_));
  for (std::size_t r = 0; r < rounds; ++r) {
    const std::size_t first = n * r / rounds, last = n * (r + 1) / rounds;
    draw_render_items(std::span<const PairItem>(render_items_).subspan(first, last - first));
    snapshot_depth();
  }
}

bool GlPairPasses::certainly_visible(const PairRef& pair) const {
  if (!certain_ || source_ != RaySource::Camera || !camera_ || written_.empty()) return false;
  const ScreenPatch& s = sph_.patch(std::size_t(pair.patch));
  if (s.x1 <= s.x0 || s.y1 <= s.y0) return false;
  // Nine pixels of the patch (first, middle, last in x and y), each on the query stride's grid
  // from the patch's first pixel, so that the query would test them.
  const int k = query_stride_;
  auto on_grid = [k](int from, int at) { return from + (at - from) / k * k; };
  const int xs[3] = {s.x0, on_grid(s.x0, (s.x0 + s.x1 - 1) / 2), on_grid(s.x0, s.x1 - 1)};
  const int ys[3] = {s.y0, on_grid(s.y0, (s.y0 + s.y1 - 1) / 2), on_grid(s.y0, s.y1 - 1)};
  for (int y : ys)
    for (int x : xs)
      if (!written_[std::size_t(y) * std::size_t(width_) + std::size_t(x)] && camera_ray_meets(x, y, pair.node))
        return true;
  return false;
}

bool GlPairPasses::camera_ray_meets(int x, int y, std::int32_t node) const {
  // The pixel's ray (PinholeCamera's, as the shaders make it), tested in double against the box
  // shrunk by 1e-5 of the largest coordinate involved: far more than the float rounding of the
  // direction and of the shaders' padded slab test, so that a hit here is a hit there.
  const BvhNode& n = bvh_.node(std::size_t(node));
  const glm::dvec3 o(camera_->origin()), dir(camera_->direction(x, y));
  const glm::dvec3 m = glm::max(glm::max(glm::abs(glm::dvec3(n.lo)), glm::abs(glm::dvec3(n.hi))), glm::abs(o));
  const double margin = 1e-5 * std::max({m.x, m.y, m.z, 1e-30});
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = double(n.lo[a]) + margin, hi = double(n.hi[a]) - margin;
    if (lo >= hi) return false;  // too thin to be sure of
    if (dir[a] == 0.0) {
      if (o[a] <= lo || o[a] >= hi) return false;
      continue;
    }
    double ta = (lo - o[a]) / dir[a], tb = (hi - o[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

void GlPairPasses::draw_render_items(std::span<const PairItem> items) {
  upload_items(items);
  fbo_.bind({0});
  bind_common(programs_.render);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(items.size()));
}

void GlPairPasses::snapshot_depth() {
  glBlitNamedFramebuffer(fbo_.id(), snapshot_fbo_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

void GlPairPasses::issue_query(std::int32_t slot, const PairRef& pair) {
  if (!batched_) {
    if (std::size_t(slot) >= slot_queries_.size()) slot_queries_.resize(std::size_t(slot) + 1, 0);
    if (slot_queries_[std::size_t(slot)] == 0) slot_queries_[std::size_t(slot)] = query_pool_.acquire();
  }
  pending_slots_.push_back(slot);
  pending_items_.push_back(item(pair));
  if (gpu_counters_) return;
  // The rays the query's fragments test: with query_stride k, those on its grid only.
  const std::uint64_t tested = active_.count_strided(drawn_over(pending_items_.back()), query_stride_);
  box_tests_ += tested;
  query_box_tests_ += tested;
}

void GlPairPasses::flush_queries() {
  if (pending_items_.empty()) return;
  upload_items(pending_items_);
  fbo_.bind({});
  bind_common(programs_.query);
  programs_.query.set("u_batched", batched_ ? 1 : 0);
  if (batched_) {
    // The depth test happens in the shader, against the snapshot (the depth buffer's copy).
    glDisable(GL_DEPTH_TEST);
    batches_.begin(pending_slots_).bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::PAIR_SAMPLES_BINDING);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(pending_items_.size()));
    ++query_draws_;
    batches_.end();
    glFlush();
    pending_slots_.clear();
    pending_items_.clear();
    return;
  }
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  for (std::size_t i = 0; i < pending_slots_.size(); ++i) {
    query_pool_.begin(slot_queries_[std::size_t(pending_slots_[i])]);
    glDrawArraysInstancedBaseInstance(GL_TRIANGLE_STRIP, 0, 4, 1, GLuint(i));
    query_pool_.end();
  }
  query_draws_ += pending_slots_.size();
  glDepthMask(GL_TRUE);
  glFlush();
  pending_slots_.clear();
  pending_items_.clear();
}

bool GlPairPasses::query_ready(std::int32_t slot) {
  return batched_ ? batches_.ready(slot) : GlQueryPool::available(slot_queries_[std::size_t(slot)]);
}

std::uint64_t GlPairPasses::query_samples(std::int32_t slot) {
  return batched_ ? batches_.samples(slot) : GlQueryPool::result(slot_queries_[std::size_t(slot)]);
}

void GlPairPasses::reset_counters() {
  box_tests_ = tri_tests_ = query_box_tests_ = query_draws_ = 0;
  if (gpu_counters_) counters_.clear_to_zero();
}

void GlPairPasses::read_counters() {
  if (!gpu_counters_) return;
  using namespace pair_layout;
  std::uint32_t c[COUNTER_WORDS] = {};
  counters_.download(c, sizeof(c));
  box_tests_ = (std::uint64_t(c[BOX_TESTS_COUNTER + 1]) << 32) | c[BOX_TESTS_COUNTER];
  tri_tests_ = (std::uint64_t(c[TRIANGLE_TESTS_COUNTER + 1]) << 32) | c[TRIANGLE_TESTS_COUNTER];
}

void GlPairPasses::read_hits(std::span<Hit> hits) {
  const std::size_t n = std::size_t(width_) * std::size_t(height_);
  if (hits.size() != n) throw std::invalid_argument("GlPairPasses::read_hits: wrong size");
  const std::vector<std::uint32_t> raw = read_texture<std::uint32_t>(hit_);
  ids_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t* r = &raw[4 * i];
    ids_[i] = r[0];
    if (r[0] == kNoHit) {
      hits[i] = Hit{};
      continue;
    }
    Hit h;
    h.prim = r[0];
    h.u = std::bit_cast<float>(r[1]);
    h.v = std::bit_cast<float>(r[2]);
    h.t = std::bit_cast<float>(r[3]);
    hits[i] = h;
  }
  gl_check("reading the hit target");
}

void GlPairPasses::read_occluded(std::span<std::uint8_t> occluded) {
  const std::size_t n = std::size_t(width_) * std::size_t(height_);
  if (occluded.size() != n) throw std::invalid_argument("GlPairPasses::read_occluded: wrong size");
  std::vector<std::uint32_t> ids(n);  // only the id channel travels (gl_readback reads every channel)
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(hit_.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_INT, GLsizei(ids.size() * 4), ids.data());
  for (std::size_t i = 0; i < n; ++i) occluded[i] = ids[i] != kNoHit ? 1 : 0;
  gl_check("reading the hit target");
}

}  // namespace oqbench::oq
