#include "renderer/oq/frame_path.hpp"

#include "oq_shaders.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_readback.hpp"
#include "renderer/oq/frame_layout.hpp"
#include "renderer/oq/frame_materials.hpp"
#include "renderer/oq/shader_assembly.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace oq {

namespace {
using frame_layout::GpuMaterial;

// One corner of the G-buffer's vertex buffer, read by the shaders as VERTEX_FLOATS floats (also a
// vertex array: position, normal, material id).
struct GpuVertex {
  glm::vec3 position;
  glm::vec3 normal;
  std::uint32_t material;
  std::uint32_t pad;
};
static_assert(sizeof(GpuVertex) == frame_layout::VERTEX_FLOATS * sizeof(float));
static_assert(offsetof(GpuVertex, normal) == 3 * sizeof(float) && offsetof(GpuVertex, material) == 6 * sizeof(float));

// A full-screen pass of the frame path: the scene's buffers and the G-buffer (frame_hits.glsl,
// frame_common.glsl) before its own body.
GlShaderProgram fullscreen_program(const char* name, const ShaderDefines& defines) {
  return GlShaderProgram::graphics(
      name, {GL_VERTEX_SHADER, "fullscreen.vert.glsl", shader_source("fullscreen.vert.glsl")},
      {GL_FRAGMENT_SHADER, name, assemble_shader({"frame_layout.glsl", "frame_hits.glsl", "frame_common.glsl"}, name)},
      defines);
}

// The G-buffer's view-projection, flipped in y (framebuffer row = image row). The thesis's
// G-buffer: the camera's near/far projection into a 24-bit depth buffer. The exact surface:
// reversed Z with an infinite far plane into a 32-bit float depth buffer (depth = near / view
// distance with glClipControl's [0, 1] depth range), whose relative precision is about 2^-24 at
// every distance, so that the depth test keeps the nearest of two surfaces a hair apart, as the
// ray tracers do, and nothing far away is clipped.
glm::mat4 view_projection(const PinholeCamera& camera, bool reversed_z) {
  const glm::mat4 flip = glm::scale(glm::mat4(1.f), glm::vec3(1.f, -1.f, 1.f));
  if (!reversed_z) return flip * camera.projection() * camera.view();
  const float f = 1.f / std::tan(glm::radians(camera.pose().fov_y_deg) * 0.5f);
  glm::mat4 p(0.f);
  p[0][0] = f * float(camera.height()) / float(camera.width());
  p[1][1] = f;
  p[2][3] = -1.f;
  p[3][2] = camera.pose().near;
  return flip * p * camera.view();
}
}  // namespace

OqFramePath::OqFramePath(OqMethod& method, int width, int height)
    : m_(method),
      width_(width),
      height_(height),
      sph_(width, height, method.params_.sph_depth, method.params_.min_patch_pixels),
      live_(sph_),
      depth_(width_, height_,
             method.params_.frame_surface == FrameSurface::Exact ? TextureFormat::Depth32F : TextureFormat::Depth24),
      normal_(width_, height_, TextureFormat::RG16F),
      diffuse_(width_, height_, TextureFormat::RGBA8),
      specular_(width_, height_, TextureFormat::RGBA8),
      optical_(width_, height_, TextureFormat::RGB16F),
      direct_(width_, height_, TextureFormat::RGBA16F),
      color_(width_, height_, TextureFormat::RGBA8) {
  const Scene& scene = *m_.scene_;
  reflections_ = scene_has_mirrors(scene) ? m_.params_.frame_reflections : 0;
  const bool exact = m_.params_.frame_surface == FrameSurface::Exact;

  gbuffer_fbo_.attach_depth(depth_);
  gbuffer_fbo_.attach_color(0, normal_);
  gbuffer_fbo_.attach_color(1, diffuse_);
  gbuffer_fbo_.attach_color(2, specular_);
  gbuffer_fbo_.attach_color(3, optical_);
  if (exact || reflections_ > 0) {
    triangle_ = GlTexture2D(width_, height_, TextureFormat::R32UI);
    gbuffer_fbo_.attach_color(4, triangle_);
  }
  try {
    gbuffer_fbo_.check_complete();
  } catch (const GlError&) {
    // RGB16F is not a required colour-renderable format: fall back to RGBA16F.
    optical_ = GlTexture2D(width_, height_, TextureFormat::RGBA16F);
    gbuffer_fbo_.attach_color(3, optical_);
    gbuffer_fbo_.check_complete();
  }
  if (exact) {
    visible_ = GlTexture2D(width_, height_, TextureFormat::R32UI);
    visibility_fbo_.attach_color(0, visible_);
    visibility_fbo_.check_complete();
  }
  shading_fbo_.attach_color(0, direct_);
  shading_fbo_.check_complete();
  composite_fbo_.attach_color(0, color_);
  composite_fbo_.check_complete();
  // Shadow rays: bounce 0 from the G-buffer, bounce k + 1 at reflection bounce k's hits.
  const int shadow_pairs = reflections_ > 0 ? 2 : 1;
  for (int p = 0; p < shadow_pairs; ++p) {
    RayTextures& t = rays_.get("frame:shadow", p);
    t.reserve(width_, height_);
    shadow_fbo_[std::size_t(p)].attach_color(0, t.origin());
    shadow_fbo_[std::size_t(p)].attach_color(1, t.direction());
    shadow_fbo_[std::size_t(p)].check_complete();
  }
  if (reflections_ > 0) {
    reflected_ = GlTexture2D(width_, height_, TextureFormat::RGBA16F);
    reflected_fbo_.attach_color(0, reflected_);
    reflected_fbo_.check_complete();
    for (int p = 0; p < std::min(reflections_, 2); ++p) {
      RayTextures& t = rays_.get("frame:reflection", p);
      t.reserve(width_, height_);
      throughput_[std::size_t(p)] = GlTexture2D(width_, height_, TextureFormat::RGBA16F);
      GlFramebuffer& f = reflect_fbo_[std::size_t(p)];
      f.attach_color(0, t.origin());
      f.attach_color(1, t.direction());
      f.attach_color(2, throughput_[std::size_t(p)]);
      f.check_complete();
    }
  }

  ShaderDefines gbuffer_defines;
  gbuffer_defines.set("TRIANGLE_ID", triangle_ ? 1LL : 0LL);
  gbuffer_ = GlShaderProgram::graphics(
      "oq-gbuffer", {GL_VERTEX_SHADER, "gbuffer.vert.glsl", shader_source("gbuffer.vert.glsl")},
      {GL_FRAGMENT_SHADER, "gbuffer.frag.glsl", assemble_shader({"frame_layout.glsl"}, "gbuffer.frag.glsl")},
      gbuffer_defines);
  ShaderDefines surface_defines;
  surface_defines.set("EXACT_SURFACE", exact ? 1LL : 0LL);
  if (exact) visibility_ = fullscreen_program("visibility.frag.glsl", surface_defines);
  shading_ = fullscreen_program("shading.frag.glsl", surface_defines);
  ray_init_ = fullscreen_program("ray_init.frag.glsl", surface_defines);
  composite_ = fullscreen_program("composite.frag.glsl", surface_defines);
  if (reflections_ > 0) {
    reflect_init_ = fullscreen_program("reflect_init.frag.glsl", surface_defines);
    reflect_shadow_ = fullscreen_program("reflect_shadow_init.frag.glsl", surface_defines);
    reflect_shade_ = fullscreen_program("reflect_shade.frag.glsl", surface_defines);
  }

  std::vector<GpuVertex> vertices(scene.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::size_t tri = i / 3;
    glm::vec3 n = scene.normals.size() == scene.positions.size() ? scene.normals[i] : glm::vec3(0.f);
    if (!(glm::dot(n, n) > 0.f)) n = scene.geometric_normal(tri);
    if (!(glm::dot(n, n) > 0.f)) n = glm::vec3(0.f, 0.f, 1.f);
    vertices[i] = GpuVertex{scene.positions[i], n, scene.material_ids[tri], 0};
  }
  vertex_count_ = GLsizei(vertices.size());
  std::vector<GpuMaterial> materials;
  for (const Material& mt : scene.materials) {
    const FrameMaterialOptics o = frame_material_optics(mt);
    materials.push_back({glm::vec4(mt.kd, mt.d), glm::vec4(mt.ks, mt.ns), glm::vec4(mt.ka, mt.ni),
                         glm::vec4(mt.ke, float(mt.illum)), glm::vec4(o.mirror, o.fresnel_ior),
                         glm::vec4(o.direct, o.takes_direct_light ? 1.f : 0.f, 0.f, 0.f)});
  }
  if (materials.empty())
    materials.push_back({glm::vec4(0.7f, 0.7f, 0.7f, 1.f), glm::vec4(0.f), glm::vec4(0.f, 0.f, 0.f, 1.f),
                         glm::vec4(0.f, 0.f, 0.f, 2.f), glm::vec4(0.f), glm::vec4(1.f, 1.f, 0.f, 0.f)});
  // A buffer of at least one element: an empty SSBO cannot be bound.
  if (vertices.empty()) vertices.push_back(GpuVertex{});
  vertices_.allocate(vertices.size() * sizeof(GpuVertex), vertices.data(), GL_STATIC_DRAW);
  materials_.allocate(materials.size() * sizeof(GpuMaterial), materials.data(), GL_STATIC_DRAW);
  glVertexArrayVertexBuffer(scene_vao_.id(), 0, vertices_.id(), 0, sizeof(GpuVertex));
  glVertexArrayAttribFormat(scene_vao_.id(), 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribFormat(scene_vao_.id(), 1, 3, GL_FLOAT, GL_FALSE, 12);
  glVertexArrayAttribIFormat(scene_vao_.id(), 2, 1, GL_UNSIGNED_INT, 24);
  for (GLuint a = 0; a < 3; ++a) {
    glVertexArrayAttribBinding(scene_vao_.id(), a, 0);
    glEnableVertexArrayAttrib(scene_vao_.id(), a);
  }
  gl_check("creating the frame path");
}

OqFramePath::~OqFramePath() = default;

std::vector<std::uint8_t> OqFramePath::live_mask(const RayTextures& rays) {
  auto sc = m_.clock_.scope("upload");
  return live_.mask(rays.origin(), rays.direction());
}

OqMethod::CastSet& OqFramePath::cast_gpu_rays(const RaySetKey& key, const RayTextures& rays, float depth_scale,
                                              std::vector<std::uint8_t> live) {
  OqMethod::CastSet& s = m_.ensure_set(key, width_, height_);
  {
    auto sc = m_.clock_.scope("upload");
    s.passes->use_ray_textures(rays.origin(), rays.direction());
    s.live_patches = live_patch_count(sph_, live);
    s.pairing->set_live_patches(std::move(live));
    if (!key.any_hit) s.passes->set_depth_scale(depth_scale);
    s.passes->clear_target();
  }
  m_.cast(s);
  return s;
}

RgbImage OqFramePath::render(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats,
                             const ShadingParams& shading) {
  if (camera.width() != width_ || camera.height() != height_)
    throw std::logic_error("OqFramePath: camera resolution differs from the frame path's");
  PassClock& clock = m_.clock_;
  const Scene& scene = *m_.scene_;
  const float diagonal = scene.bounds().diagonal();
  const bool reversed_z = depth_.format() == TextureFormat::Depth32F;
  const glm::mat4 vp = view_projection(camera, reversed_z);
  const glm::mat4 inv_vp = glm::inverse(vp);
  const glm::vec3 eye = camera.origin();
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  {
    auto s = clock.scope("gbuffer");
    gbuffer_fbo_.bind();
    if (reversed_z) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    gbuffer_fbo_.clear_depth(reversed_z ? 0.f : 1.f);
    for (int i = 0; i < 4; ++i) gbuffer_fbo_.clear_color(i, 0.f, 0.f, 0.f, 0.f);
    if (triangle_) gbuffer_fbo_.clear_color_uint(4, kNoHit);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(reversed_z ? GL_GREATER : GL_LESS);
    glDepthMask(GL_TRUE);
    gbuffer_.use();
    gbuffer_.set("u_view_projection", vp);
    gbuffer_.set("u_eye", eye);
    materials_.bind_base(GL_SHADER_STORAGE_BUFFER, frame_layout::MATERIAL_BINDING);
    scene_vao_.bind();
    if (vertex_count_ > 0) glDrawArrays(GL_TRIANGLES, 0, vertex_count_);
    if (reversed_z) glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);  // the pair passes' convention
  }
  glDisable(GL_DEPTH_TEST);
  // Full-screen passes: the G-buffer at units 0..3 (frame_common.glsl), the triangle ids at 6 (the
  // visibility pass's where it ran), the scene's buffers.
  auto bind_frame_inputs = [&] {
    glDisable(GL_DEPTH_TEST);
    empty_vao_.bind();
    depth_.bind_unit(frame_layout::DEPTH_UNIT);
    normal_.bind_unit(frame_layout::NORMAL_UNIT);
    diffuse_.bind_unit(frame_layout::DIFFUSE_UNIT);
    specular_.bind_unit(frame_layout::SPECULAR_UNIT);
    if (visible_) {
      visible_.bind_unit(frame_layout::TRIANGLE_UNIT);
    } else if (triangle_) {
      triangle_.bind_unit(frame_layout::TRIANGLE_UNIT);
    }
    materials_.bind_base(GL_SHADER_STORAGE_BUFFER, frame_layout::MATERIAL_BINDING);
    vertices_.bind_base(GL_SHADER_STORAGE_BUFFER, frame_layout::VERTEX_BINDING);
  };
  for (const GlShaderProgram* p :
       {&visibility_, &shading_, &ray_init_, &composite_, &reflect_init_, &reflect_shadow_, &reflect_shade_}) {
    if (!*p) continue;
    p->set("u_inverse_view_projection", inv_vp);
    p->set("u_size", glm::ivec2(width_, height_));
    p->set("u_cam_org", camera.origin());
    p->set("u_cam_w", camera.forward());
    p->set("u_cam_du", camera.du());
    p->set("u_cam_dv", camera.dv());
    p->set("u_light", light);
    p->set("u_scene_diagonal", diagonal);
  }
  bind_frame_inputs();
  if (visible_) {
    auto s = clock.scope("gbuffer");
    triangle_.bind_unit(frame_layout::TRIANGLE_UNIT);  // the rasterized ids in, the resolved ones out
    visibility_fbo_.bind();
    visibility_.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
    visible_.bind_unit(frame_layout::TRIANGLE_UNIT);
  }
  {
    auto s = clock.scope("shading");
    shading_fbo_.bind();
    shading_.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  {
    auto s = clock.scope("ray_init");
    const CameraPose& pose = camera.pose();
    ray_init_.set("u_depth_error", float((double(pose.far) - pose.near) / (double(pose.near) * pose.far) * 0x1p-24));
    shadow_fbo_[0].bind();
    ray_init_.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  // The shadow rays, from the textures just written, through the pairing (their own QPH).
  std::vector<OqMethod::CastSet*> cast_sets;
  shadow_written_ = {0, -1};
  reflection_written_ = {-1, -1};
  RayTextures& primary_shadow_rays = rays_.get("frame:shadow", 0);
  shadow_live_ = live_mask(primary_shadow_rays);
  OqMethod::CastSet& shadows =
      cast_gpu_rays(RaySetKey{"frame:shadow", 0, true, RaySource::Textures}, primary_shadow_rays, 1.f, shadow_live_);
  cast_sets.push_back(&shadows);

  bounces_cast_ = 0;
  if (reflections_ > 0) reflected_fbo_.clear_color(0, 0.f, 0.f, 0.f, 0.f);
  const float reflection_depth_scale = depth_scale_for(2.0 * double(diagonal));
  const OqMethod::CastSet* previous = nullptr;
  for (int k = 0; k < reflections_; ++k) {
    const std::size_t p = std::size_t(k & 1), q = 1 - p;  // this bounce's parity, the previous one's
    RayTextures& rays = rays_.get("frame:reflection", k);
    {
      auto s = clock.scope("ray_init");
      bind_frame_inputs();
      reflect_fbo_[p].bind();
      reflect_init_.use();
      reflect_init_.set("u_bounce", k);
      reflect_init_.set("u_min_throughput", shading.min_throughput);
      if (previous) {
        const RayTextures& prev = rays_.get("frame:reflection", k - 1);
        prev.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
        prev.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
        previous->passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
        throughput_[q].bind_unit(frame_layout::THROUGHPUT_UNIT);
      }
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    reflection_written_[p] = k;
    // No live reflection ray left: the later bounces have none either.
    std::vector<std::uint8_t> live = live_mask(rays);
    if (live.empty() || live[0] == 0) break;
    OqMethod::CastSet& refl = cast_gpu_rays(RaySetKey{"frame:reflection", k, false, RaySource::Textures}, rays,
                                            reflection_depth_scale, std::move(live));
    cast_sets.push_back(&refl);
    bounces_cast_ = k + 1;
    const std::size_t shadow_parity = std::size_t((k + 1) & 1);
    RayTextures& shadow_rays = rays_.get("frame:shadow", k + 1);
    {
      auto s = clock.scope("ray_init");
      bind_frame_inputs();
      shadow_fbo_[shadow_parity].bind();
      reflect_shadow_.use();
      rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
      rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
      refl.passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    shadow_written_[shadow_parity] = k + 1;
    OqMethod::CastSet& shadow = cast_gpu_rays(RaySetKey{"frame:shadow", k + 1, true, RaySource::Textures}, shadow_rays,
                                              1.f, live_mask(shadow_rays));
    cast_sets.push_back(&shadow);
    {
      auto s = clock.scope("shading");
      bind_frame_inputs();
      reflected_fbo_.bind();
      reflect_shade_.use();
      reflect_shade_.set("u_ambient", shading.ambient);
      reflect_shade_.set("u_environment", shading.environment);
      rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
      rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
      refl.passes->hit_texture().bind_unit(frame_layout::HITS_UNIT);
      throughput_[p].bind_unit(frame_layout::THROUGHPUT_UNIT);
      shadow_rays.origin().bind_unit(frame_layout::SHADOW_ORG_UNIT);
      shadow_rays.direction().bind_unit(frame_layout::SHADOW_DIR_UNIT);
      shadow.passes->hit_texture().bind_unit(frame_layout::SHADOW_HITS_UNIT);
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      glBlendEquation(GL_FUNC_ADD);
      glDrawArrays(GL_TRIANGLES, 0, 3);
      glDisable(GL_BLEND);
    }
    previous = &refl;
  }
  {
    auto s = clock.scope("composite");
    bind_frame_inputs();
    composite_fbo_.bind();
    composite_.use();
    composite_.set("u_ambient", glm::vec3(shading.ambient));
    composite_.set("u_background", shading.background);
    composite_.set("u_reflections", bounces_cast_ > 0);
    direct_.bind_unit(frame_layout::DIRECT_UNIT);
    shadows.passes->hit_texture().bind_unit(frame_layout::PRIMARY_SHADOW_HITS_UNIT);
    primary_shadow_rays.origin().bind_unit(frame_layout::RAYS_ORG_UNIT);
    primary_shadow_rays.direction().bind_unit(frame_layout::RAYS_DIR_UNIT);
    if (bounces_cast_ > 0) reflected_.bind_unit(frame_layout::REFLECTED_UNIT);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  RgbImage image;
  {
    auto s = clock.scope("readback");
    image.width = width_;
    image.height = height_;
    // RGBA8, bottom-up rows as GL stores them: the G-buffer's flipped projection put image row y
    // at framebuffer row y, so they are already in image order.
    const std::vector<std::uint8_t> rgba = read_texture<std::uint8_t>(color_);
    image.pixels.resize(rgba.size() / 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      image.pixels[i] = glm::vec3(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]) / 255.f;
  }
  m_.report_times(stats);
  // The frame's cast time is all of its GPU work: every pass but the read-back (query_wait is part
  // of "query"), where a cast of rays counts only the four pairing steps.
  stats.cast_ms = 0.0;
  for (const auto& [pass, ms] : stats.pass_ms)
    if (pass != "readback" && pass != "query_wait") stats.cast_ms += ms;
  for (OqMethod::CastSet* s : cast_sets) m_.add_counters(*s, stats, m_.params_.gpu_counters);
  gl_check("rendering a frame");
  return image;
}

RayImage OqFramePath::read_rays(const char* type, int bounce, const std::array<int, 2>& written) const {
  const RayTextures* t = rays_.find(type, bounce);
  if (bounce < 0 || !t || written[std::size_t(bounce & 1)] != bounce)
    throw std::out_of_range(std::string("OqFramePath: the ") + type + " rays of bounce " + std::to_string(bounce) +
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
  return read_rays("frame:reflection", bounce, reflection_written_);
}

std::vector<Hit> OqFramePath::read_reflection_hits(int bounce) const {
  if (bounce < 0 || bounce >= bounces_cast_)
    throw std::out_of_range("OqFramePath: reflection bounce " + std::to_string(bounce) + " was not cast");
  const auto it = m_.sets_.find(RaySetKey{"frame:reflection", bounce, false, RaySource::Textures});
  std::vector<Hit> hits(std::size_t(width_) * std::size_t(height_));
  it->second.passes->read_hits(hits);
  return hits;
}

RayImage OqFramePath::read_shadow_rays(int bounce) const { return read_rays("frame:shadow", bounce, shadow_written_); }

std::vector<std::uint8_t> OqFramePath::read_shadow_occluded(int bounce) const {
  if (bounce < 0 || bounce > bounces_cast_)
    throw std::out_of_range("OqFramePath: shadow bounce " + std::to_string(bounce) + " was not cast");
  const auto it = m_.sets_.find(RaySetKey{"frame:shadow", bounce, true, RaySource::Textures});
  std::vector<std::uint8_t> occluded(std::size_t(width_) * std::size_t(height_));
  it->second.passes->read_occluded(occluded);
  return occluded;
}

}  // namespace oq
