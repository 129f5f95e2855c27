#include "renderer/oq/frame/frame_gbuffer.hpp"

#include "oq_shaders.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/shader_assembly.hpp"
#include "renderer/oq/frame/frame_layout.hpp"
#include "renderer/oq/frame/frame_materials.hpp"

#include <cstddef>
#include <vector>

namespace oqbench::oq {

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
TextureFormat depth_format(FrameDepth d, bool exact) {
  switch (d) {
    case FrameDepth::Depth32F: return TextureFormat::Depth32F;
    case FrameDepth::Depth24: return TextureFormat::Depth24;
    case FrameDepth::Depth16: return TextureFormat::Depth16;
    default: return exact ? TextureFormat::Depth32F : TextureFormat::Depth24;
  }
}
}  // namespace

FrameGBuffer::FrameGBuffer(const Scene& scene, int width, int height, const FrameGBufferChannels& channels,
                           FrameDepth depth)
    : width_(width),
      height_(height),
      reversed_z_(channels.exact && depth_format(depth, channels.exact) == TextureFormat::Depth32F) {
  create_targets(channels, depth_format(depth, channels.exact));
  ShaderDefines gbuffer_defines;
  gbuffer_defines.set("TRIANGLE_ID", triangle_ ? 1LL : 0LL);
  gbuffer_defines.set("OPTICAL", optical_ ? 1LL : 0LL);
  gbuffer_ = GlShaderProgram::graphics(
      "oq-gbuffer", {GL_VERTEX_SHADER, "gbuffer.vert.glsl", shader_source("gbuffer.vert.glsl")},
      {GL_FRAGMENT_SHADER, "gbuffer.frag.glsl", assemble_shader({"frame_layout.glsl"}, "gbuffer.frag.glsl")},
      gbuffer_defines);
  if (channels.exact) {
    ShaderDefines surface_defines;
    surface_defines.set("EXACT_SURFACE", 1LL);
    visibility_ = fullscreen_program("visibility.frag.glsl", surface_defines);
  }
  upload_scene(scene);
  gl_check("creating the frame path's G-buffer");
}

void FrameGBuffer::create_targets(const FrameGBufferChannels& channels, TextureFormat depth_format) {
  const GpuPoolScope pool(GpuPool::gbuffer);
  depth_ = GlTexture2D(width_, height_, depth_format, "G-buffer depth");
  normal_ = GlTexture2D(width_, height_, TextureFormat::RG16F, "G-buffer normal");
  diffuse_ = GlTexture2D(width_, height_, TextureFormat::RGBA8, "G-buffer diffuse");
  specular_ = GlTexture2D(width_, height_, TextureFormat::RGBA8, "G-buffer specular");
  gbuffer_fbo_.attach_depth(depth_);
  gbuffer_fbo_.attach_color(0, normal_);
  gbuffer_fbo_.attach_color(1, diffuse_);
  gbuffer_fbo_.attach_color(2, specular_);
  if (channels.optical) {
    optical_ = GlTexture2D(width_, height_, TextureFormat::RGB16F, "G-buffer optical");
    gbuffer_fbo_.attach_color(3, optical_);
  }
  if (channels.exact || channels.triangle_ids) {
    triangle_ = GlTexture2D(width_, height_, TextureFormat::R32UI, "G-buffer triangle ids");
    gbuffer_fbo_.attach_color(4, triangle_);
  }
  try {
    gbuffer_fbo_.check_complete();
  } catch (const GlError&) {
    if (!optical_) throw;
    // RGB16F is not a required colour-renderable format: fall back to RGBA16F.
    optical_ = GlTexture2D(width_, height_, TextureFormat::RGBA16F, "G-buffer optical");
    gbuffer_fbo_.attach_color(3, optical_);
    gbuffer_fbo_.check_complete();
  }
  if (channels.exact) {
    visible_ = GlTexture2D(width_, height_, TextureFormat::R32UI, "G-buffer visibility");
    visibility_fbo_.attach_color(0, visible_);
    visibility_fbo_.check_complete();
  }
}

void FrameGBuffer::upload_scene(const Scene& scene) {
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
  const GpuPoolScope pool(GpuPool::scene);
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
  vertices_.set_label("G-buffer vertices");
  vertices_.allocate(vertices.size() * sizeof(GpuVertex), vertices.data(), GL_STATIC_DRAW);
  materials_.set_label("G-buffer materials");
  materials_.allocate(materials.size() * sizeof(GpuMaterial), materials.data(), GL_STATIC_DRAW);
  glVertexArrayVertexBuffer(scene_vao_.id(), 0, vertices_.id(), 0, sizeof(GpuVertex));
  glVertexArrayAttribFormat(scene_vao_.id(), 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribFormat(scene_vao_.id(), 1, 3, GL_FLOAT, GL_FALSE, 12);
  glVertexArrayAttribIFormat(scene_vao_.id(), 2, 1, GL_UNSIGNED_INT, 24);
  for (GLuint a = 0; a < 3; ++a) {
    glVertexArrayAttribBinding(scene_vao_.id(), a, 0);
    glEnableVertexArrayAttrib(scene_vao_.id(), a);
  }
}

void FrameGBuffer::render(const PinholeCamera& camera, const FrameView& view, PassClock& clock) {
  auto s = clock.scope("gbuffer");
  rasterize(frame_view_projection(camera, reversed_z()), camera.origin());
  if (visible_) resolve_visibility(view);
}

void FrameGBuffer::rasterize(const glm::mat4& view_projection, const glm::vec3& eye) {
  const bool reversed = reversed_z();
  gbuffer_fbo_.bind();
  if (reversed) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  gbuffer_fbo_.clear_depth(reversed ? 0.f : 1.f);
  for (int i = 0; i < (optical_ ? 4 : 3); ++i) gbuffer_fbo_.clear_color(i, glm::vec4(0.f));
  if (triangle_) gbuffer_fbo_.clear_color(4, glm::uvec4(kNoHit, 0u, 0u, 0u));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(reversed ? GL_GREATER : GL_LESS);
  glDepthMask(GL_TRUE);
  gbuffer_.use();
  gbuffer_.set("u_view_projection", view_projection);
  gbuffer_.set("u_eye", eye);
  materials_.bind_base(GL_SHADER_STORAGE_BUFFER, frame_layout::MATERIAL_BINDING);
  scene_vao_.bind();
  if (vertex_count_ > 0) glDrawArrays(GL_TRIANGLES, 0, vertex_count_);
  if (reversed) glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);  // the pair passes' convention
  glDisable(GL_DEPTH_TEST);
}

void FrameGBuffer::resolve_visibility(const FrameView& view) {
  bind_inputs();
  triangle_.bind_unit(frame_layout::TRIANGLE_UNIT);  // the rasterized ids in, the resolved ones out
  visibility_fbo_.bind();
  visibility_.use();
  set_frame_view(visibility_, view);
  draw_fullscreen();
}

void FrameGBuffer::bind_inputs() const {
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
}

}  // namespace oqbench::oq
