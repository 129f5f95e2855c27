#include "renderer/oq/frame/frame_path.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_readback.hpp"
#include "renderer/oq/frame/frame_layout.hpp"
#include "renderer/oq/frame/frame_materials.hpp"
#include "renderer/oq/passes/depth_scale.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace oqbench::oq {

OqFramePath::OqFramePath(const OqParams& params, const Scene& scene, RaySetPairings& pairings, int width, int height,
                         bool optical)
    : params_(params),
      scene_(scene),
      pairings_(pairings),
      width_(width),
      height_(height),
      reflections_(scene_has_mirrors(scene) ? params.frame_reflections : 0),
      sph_(width, height, params.sph_depth, params.min_patch_pixels),
      live_(sph_),
      gbuffer_(scene, width, height,
               FrameGBufferChannels{params.frame_surface == FrameSurface::Exact, reflections_ > 0, optical},
               params.frame_depth),
      direct_(width, height, TextureFormat::RGBA16F),
      color_(width, height, TextureFormat::RGBA8) {
  create_targets();
  create_programs();
  gl_check("creating the frame path");
}

OqFramePath::~OqFramePath() = default;

void OqFramePath::create_targets() {
  shading_fbo_.attach_color(0, direct_);
  shading_fbo_.check_complete();
  composite_fbo_.attach_color(0, color_);
  composite_fbo_.check_complete();
  // Shadow rays: bounce 0 from the G-buffer, in textures of their own (the composite reads them
  // after every bounce); bounce k + 1 at reflection bounce k's hits, ping-pong by parity.
  for (int b = 0; b <= std::min(reflections_, 2); ++b) {
    RayTextures& t = shadow_textures(b);
    t.reserve(width_, height_);
    GlFramebuffer& f = shadow_fbo(b);
    f.attach_color(0, t.origin());
    f.attach_color(1, t.direction());
    f.check_complete();
  }
  if (reflections_ == 0) return;
  reflected_ = GlTexture2D(width_, height_, TextureFormat::RGBA16F, "frame reflected colour");
  reflected_fbo_.attach_color(0, reflected_);
  reflected_fbo_.check_complete();
  for (int p = 0; p < std::min(reflections_, 2); ++p) {
    RayTextures& t = reflection_rays_[std::size_t(p)];
    t.reserve(width_, height_);
    throughput_[std::size_t(p)] = GlTexture2D(width_, height_, TextureFormat::RGBA16F, "frame throughput");
    GlFramebuffer& f = reflect_fbo_[std::size_t(p)];
    f.attach_color(0, t.origin());
    f.attach_color(1, t.direction());
    f.attach_color(2, throughput_[std::size_t(p)]);
    f.check_complete();
  }
}

void OqFramePath::create_programs() {
  ShaderDefines surface_defines;
  surface_defines.set("EXACT_SURFACE", params_.frame_surface == FrameSurface::Exact ? 1LL : 0LL);
  shading_ = fullscreen_program("shading.frag.glsl", surface_defines);
  ray_init_ = fullscreen_program("ray_init.frag.glsl", surface_defines, {"shadow_ray_init.glsl"});
  composite_ = fullscreen_program("composite.frag.glsl", surface_defines);
  if (reflections_ == 0) return;
  reflect_init_ = fullscreen_program("reflect_init.frag.glsl", surface_defines);
  reflect_shadow_ = fullscreen_program("reflect_shadow_init.frag.glsl", surface_defines, {"shadow_ray_init.glsl"});
  reflect_shade_ = fullscreen_program("reflect_shade.frag.glsl", surface_defines);
}

RgbImage OqFramePath::render(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats,
                             const ShadingParams& shading) {
  if (camera.width() != width_ || camera.height() != height_)
    throw std::logic_error("OqFramePath: camera resolution differs from the frame path's");
  view_.inverse_view_projection = glm::inverse(frame_view_projection(camera, gbuffer_.reversed_z()));
  view_.size = glm::ivec2(width_, height_);
  view_.cam_org = camera.origin();
  view_.cam_w = camera.forward();
  view_.cam_du = camera.du();
  view_.cam_dv = camera.dv();
  view_.cam_w_d = camera.forward_d();
  view_.cam_du_d = camera.du_d();
  view_.cam_dv_d = camera.dv_d();
  view_.light = light;
  view_.scene_diagonal = scene_.bounds().diagonal();
  view_.offset_scale = shading.ray_offset_scale;
  for (const GlShaderProgram* p :
       {&shading_, &ray_init_, &composite_, &reflect_init_, &reflect_shadow_, &reflect_shade_})
    if (*p) set_frame_view(*p, view_);
  cast_sets_.clear();
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);

  gbuffer_.render(camera, view_, pairings_.clock());
  shade_direct();
  init_primary_shadow_rays(camera);
  CastSet& shadows = cast_primary_shadow_rays();
  cast_reflections(shading);
  composite(shadows, shading);
  RgbImage image = read_color();
  report(stats);
  gl_check("rendering a frame");
  return image;
}

void OqFramePath::shade_direct() {
  auto s = pairings_.clock().scope("shading");
  gbuffer_.bind_inputs();
  shading_fbo_.bind();
  shading_.use();
  draw_fullscreen();
}

void OqFramePath::init_primary_shadow_rays(const PinholeCamera& camera) {
  auto s = pairings_.clock().scope("ray_init");
  const CameraPose& pose = camera.pose();
  ray_init_.set("u_depth_error",
                float((double(pose.far) - pose.near) / (double(pose.near) * pose.far) * gbuffer_.depth_step()));
  shadow_fbo(0).bind();
  ray_init_.use();
  draw_fullscreen();
}

CastSet& OqFramePath::cast_primary_shadow_rays() {
  shadow_written_ = {-1, -1};
  reflection_written_ = {-1, -1};
  RayTextures& rays = shadow_textures(0);
  shadow_live_ = live_mask(rays);
  return cast_gpu_rays(RaySetKey::frame_shadows(0), rays, 1.f, shadow_live_);
}

void OqFramePath::cast_reflections(const ShadingParams& shading) {
  bounces_cast_ = 0;
  if (reflections_ == 0) return;
  reflected_fbo_.clear_color(0, glm::vec4(0.f));
  const float depth_scale = depth_scale_for(2.0 * double(view_.scene_diagonal));
  const CastSet* previous = nullptr;
  for (int k = 0; k < reflections_; ++k) {
    init_reflection_rays(k, previous, shading);
    // No live reflection ray left: the later bounces have none either.
    const RayTextures& rays = reflection_textures(k);
    std::vector<std::uint8_t> live = live_mask(rays);
    if (live.empty() || live[0] == 0) break;
    const CastSet& reflections = cast_gpu_rays(RaySetKey::frame_reflections(k), rays, depth_scale, std::move(live));
    bounces_cast_ = k + 1;
    init_reflection_shadow_rays(k, reflections);
    const RayTextures& shadow_rays = shadow_textures(k + 1);
    const CastSet& shadows = cast_gpu_rays(RaySetKey::frame_shadows(k + 1), shadow_rays, 1.f, live_mask(shadow_rays));
    shade_reflection(k, reflections, shadows, shading);
    previous = &reflections;
  }
}

void OqFramePath::init_reflection_rays(int k, const CastSet* previous, const ShadingParams& shading) {
  const std::size_t p = std::size_t(k & 1), q = 1 - p;  // this bounce's parity, the previous one's
  auto s = pairings_.clock().scope("ray_init");
  gbuffer_.bind_inputs();
  reflect_fbo_[p].bind();
  reflect_init_.use();
  reflect_init_.set("u_bounce", k);
  reflect_init_.set("u_min_throughput", shading.min_throughput);
  if (previous) {
    const RayTextures& prev = reflection_textures(k - 1);
    prev.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
    prev.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
    previous->passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
    throughput_[q].bind_unit(frame_layout::THROUGHPUT_UNIT);
  }
  draw_fullscreen();
  reflection_written_[p] = k;
}

void OqFramePath::init_reflection_shadow_rays(int k, const CastSet& reflections) {
  const std::size_t parity = std::size_t((k + 1) & 1);
  const RayTextures& rays = reflection_textures(k);
  auto s = pairings_.clock().scope("ray_init");
  gbuffer_.bind_inputs();
  shadow_fbo(k + 1).bind();
  reflect_shadow_.use();
  rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
  rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
  reflections.passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
  draw_fullscreen();
  shadow_written_[parity] = k + 1;
}

void OqFramePath::shade_reflection(int k, const CastSet& reflections, const CastSet& shadows,
                                   const ShadingParams& shading) {
  const RayTextures& rays = reflection_textures(k);
  const RayTextures& shadow_rays = shadow_textures(k + 1);
  auto s = pairings_.clock().scope("shading");
  gbuffer_.bind_inputs();
  reflected_fbo_.bind();
  reflect_shade_.use();
  reflect_shade_.set("u_ambient", shading.ambient);
  reflect_shade_.set("u_environment", shading.environment);
  rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
  rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
  reflections.passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
  throughput_[std::size_t(k & 1)].bind_unit(frame_layout::THROUGHPUT_UNIT);
  shadow_rays.origin().bind_unit(frame_layout::SHADOW_ORG_UNIT);
  shadow_rays.direction().bind_unit(frame_layout::SHADOW_DIR_UNIT);
  shadows.passes->hit_texture().bind_unit(frame_layout::SHADOW_HITS_UNIT);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  glBlendEquation(GL_FUNC_ADD);
  draw_fullscreen();
  glDisable(GL_BLEND);
}

void OqFramePath::composite(const CastSet& shadows, const ShadingParams& shading) {
  const RayTextures& shadow_rays = shadow_textures(0);
  auto s = pairings_.clock().scope("composite");
  gbuffer_.bind_inputs();
  composite_fbo_.bind();
  composite_.use();
  composite_.set("u_ambient", glm::vec3(shading.ambient));
  composite_.set("u_background", shading.background);
  composite_.set("u_reflections", bounces_cast_ > 0);
  direct_.bind_unit(frame_layout::DIRECT_UNIT);
  shadows.passes->hit_texture().bind_unit(frame_layout::PRIMARY_SHADOW_HITS_UNIT);
  shadow_rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
  shadow_rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
  if (bounces_cast_ > 0) reflected_.bind_unit(frame_layout::REFLECTED_UNIT);
  draw_fullscreen();
}

RgbImage OqFramePath::read_color() {
  auto s = pairings_.clock().scope("readback");
  RgbImage image;
  image.width = width_;
  image.height = height_;
  // RGBA8, bottom-up rows as GL stores them: the G-buffer's flipped projection put image row y
  // at framebuffer row y, so they are already in image order.
  const std::vector<std::uint8_t> rgba = read_texture<std::uint8_t>(color_);
  image.pixels.resize(rgba.size() / 4);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = glm::vec3(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]) / 255.f;
  return image;
}

void OqFramePath::report(FrameStats& stats) {
  pairings_.report_times(stats, CastRow::Frame);  // cast_ms: all of the frame's GPU work
  for (CastSet* s : cast_sets_) pairings_.add_counters(*s, stats, params_.gpu_counters);
}

std::vector<std::uint8_t> OqFramePath::live_mask(const RayTextures& rays) {
  auto sc = pairings_.clock().scope("upload");
  return live_.mask(rays.origin(), rays.direction());
}

CastSet& OqFramePath::cast_gpu_rays(const RaySetKey& key, const RayTextures& rays, float depth_scale,
                                    std::vector<std::uint8_t> live) {
  CastSet& s = pairings_.ensure(key, width_, height_);
  {
    auto sc = pairings_.clock().scope("upload");
    s.passes->use_ray_textures(rays.origin(), rays.direction());
    pairings_.set_live_patches(s, std::move(live));
    if (!key.any_hit) s.passes->set_depth_scale(depth_scale);
    s.passes->clear_target();
  }
  pairings_.cast(s);
  cast_sets_.push_back(&s);
  return s;
}

RayImage OqFramePath::read_rays(const RaySetKey& set, const RayTextures* t, const std::array<int, 2>& written) const {
  const int bounce = set.bounce;
  if (bounce < 0 || !t || !t->origin() || written[std::size_t(bounce & 1)] != bounce)
    throw std::out_of_range("OqFramePath: the " + ray_set_name(set) + " rays of bounce " + std::to_string(bounce) +
                            " are not held (each ping-pong pair holds the last bounce written into it)");
  const std::size_t n = std::size_t(width_) * std::size_t(height_);
  const std::vector<float> org = read_texture<float>(t->origin(), width_, height_);
  const std::vector<float> dir = read_texture<float>(t->direction(), width_, height_);
  gl_check("reading rays back");
  RayImage out(width_, height_);
  for (std::size_t i = 0; i < n; ++i) {
    Ray& r = out.rays[i];
    r.org = glm::vec3(org[4 * i], org[4 * i + 1], org[4 * i + 2]);
    r.tnear = org[4 * i + 3];
    r.dir = glm::vec3(dir[4 * i], dir[4 * i + 1], dir[4 * i + 2]);
    r.tfar = dir[4 * i + 3];
  }
  return out;
}

RayImage OqFramePath::read_reflection_rays(int bounce) const {
  return read_rays(RaySetKey::frame_reflections(bounce), bounce >= 0 ? &reflection_textures(bounce) : nullptr,
                   reflection_written_);
}

std::vector<Hit> OqFramePath::read_reflection_hits(int bounce) const {
  if (bounce < 0 || bounce >= bounces_cast_)
    throw std::out_of_range("OqFramePath: reflection bounce " + std::to_string(bounce) + " was not cast");
  const CastSet* s = pairings_.find(RaySetKey::frame_reflections(bounce));
  std::vector<Hit> hits(std::size_t(width_) * std::size_t(height_));
  s->passes->read_hits(hits);
  return hits;
}

RayImage OqFramePath::read_shadow_rays(int bounce) const {
  if (bounce == 0) {
    if (!pairings_.find(RaySetKey::frame_shadows(0))) throw std::out_of_range("OqFramePath: no frame rendered yet");
    return read_rays(RaySetKey::frame_shadows(0), &primary_shadow_rays_, {0, -1});
  }
  return read_rays(RaySetKey::frame_shadows(bounce),
                   bounce > 0 ? &bounce_shadow_rays_[std::size_t(bounce & 1)] : nullptr, shadow_written_);
}

RayTextures& OqFramePath::shadow_textures(int bounce) {
  return bounce == 0 ? primary_shadow_rays_ : bounce_shadow_rays_[std::size_t(bounce & 1)];
}

GlFramebuffer& OqFramePath::shadow_fbo(int bounce) {
  return bounce == 0 ? shadow_fbo_[0] : shadow_fbo_[1 + std::size_t(bounce & 1)];
}

std::vector<std::uint8_t> OqFramePath::read_shadow_occluded(int bounce) const {
  if (bounce < 0 || bounce > bounces_cast_)
    throw std::out_of_range("OqFramePath: shadow bounce " + std::to_string(bounce) + " was not cast");
  const CastSet* s = pairings_.find(RaySetKey::frame_shadows(bounce));
  std::vector<std::uint8_t> occluded(std::size_t(width_) * std::size_t(height_));
  s->passes->read_occluded(occluded);
  return occluded;
}

}  // namespace oqbench::oq
