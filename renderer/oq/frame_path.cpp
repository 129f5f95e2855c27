#include "renderer/oq/frame_path.hpp"

#include "oq_shaders.hpp"
#include "renderer/gl/gl_error.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <string>
#include <vector>

namespace oq {

namespace {
struct GpuVertex {
  glm::vec3 position;
  glm::vec3 normal;
  std::uint32_t material;
  std::uint32_t pad;
};
static_assert(sizeof(GpuVertex) == 32);

struct GpuMaterial {
  glm::vec4 kd_d, ks_ns, ka_ni, ke_illum;
};

std::string with_frame_common(const char* body) {
  std::string s = "#version 450 core\n";
  s += shader_source("frame_common.glsl");
  s += "\n#line 1\n";
  s += shader_source(body);
  return s;
}

GlShaderProgram fullscreen_program(const char* name, const std::string& fragment) {
  return GlShaderProgram::graphics(name, {GL_VERTEX_SHADER, "fullscreen.vert.glsl", shader_source("fullscreen.vert.glsl")},
                                   {GL_FRAGMENT_SHADER, name, fragment});
}

// The G-buffer's view-projection: the camera's, flipped in y (framebuffer row = image row).
glm::mat4 view_projection(const PinholeCamera& camera) {
  const glm::mat4 flip = glm::scale(glm::mat4(1.f), glm::vec3(1.f, -1.f, 1.f));
  return flip * camera.projection() * camera.view();
}
}  // namespace

OqFramePath::OqFramePath(OqMethod& method)
    : m_(method), width_(method.sph()->width()), height_(method.sph()->height()),
      depth_(width_, height_, TextureFormat::Depth24), normal_(width_, height_, TextureFormat::RG16F),
      diffuse_(width_, height_, TextureFormat::RGBA8), specular_(width_, height_, TextureFormat::RGBA8),
      optical_(width_, height_, TextureFormat::RGB16F), direct_(width_, height_, TextureFormat::RGBA16F),
      shadow_org_(width_, height_, TextureFormat::RGBA32F), shadow_dir_(width_, height_, TextureFormat::RGBA32F),
      color_(width_, height_, TextureFormat::RGBA8) {
  gbuffer_fbo_.attach_depth(depth_);
  gbuffer_fbo_.attach_color(0, normal_);
  gbuffer_fbo_.attach_color(1, diffuse_);
  gbuffer_fbo_.attach_color(2, specular_);
  gbuffer_fbo_.attach_color(3, optical_);
  try {
    gbuffer_fbo_.check_complete();
  } catch (const GlError&) {
    // RGB16F is not a required colour-renderable format: fall back to RGBA16F.
    optical_ = GlTexture2D(width_, height_, TextureFormat::RGBA16F);
    gbuffer_fbo_.attach_color(3, optical_);
    gbuffer_fbo_.check_complete();
  }
  shading_fbo_.attach_color(0, direct_);
  shading_fbo_.check_complete();
  ray_init_fbo_.attach_color(0, shadow_org_);
  ray_init_fbo_.attach_color(1, shadow_dir_);
  ray_init_fbo_.check_complete();
  composite_fbo_.attach_color(0, color_);
  composite_fbo_.check_complete();

  gbuffer_ = GlShaderProgram::graphics("oq-gbuffer", {GL_VERTEX_SHADER, "gbuffer.vert.glsl", shader_source("gbuffer.vert.glsl")},
                                       {GL_FRAGMENT_SHADER, "gbuffer.frag.glsl", shader_source("gbuffer.frag.glsl")});
  shading_ = fullscreen_program("shading.frag.glsl", with_frame_common("shading.frag.glsl"));
  ray_init_ = fullscreen_program("ray_init.frag.glsl", with_frame_common("ray_init.frag.glsl"));
  composite_ = fullscreen_program("composite.frag.glsl", with_frame_common("composite.frag.glsl"));

  const Scene& scene = *m_.scene_;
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
  for (const Material& mt : scene.materials)
    materials.push_back({glm::vec4(mt.kd, mt.d), glm::vec4(mt.ks, mt.ns), glm::vec4(mt.ka, mt.ni),
                         glm::vec4(mt.ke, float(mt.illum))});
  if (materials.empty()) materials.push_back({glm::vec4(0.7f, 0.7f, 0.7f, 1.f), glm::vec4(0.f), glm::vec4(0.f, 0.f, 0.f, 1.f), glm::vec4(0.f, 0.f, 0.f, 2.f)});
  vertices_.allocate(vertices.size() * sizeof(GpuVertex), vertices.data(), GL_STATIC_DRAW);
  materials_.allocate(materials.size() * sizeof(GpuMaterial), materials.data(), GL_STATIC_DRAW);
  glCreateVertexArrays(1, &scene_vao_);
  glVertexArrayVertexBuffer(scene_vao_, 0, vertices_.id(), 0, sizeof(GpuVertex));
  glVertexArrayAttribFormat(scene_vao_, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribFormat(scene_vao_, 1, 3, GL_FLOAT, GL_FALSE, 12);
  glVertexArrayAttribIFormat(scene_vao_, 2, 1, GL_UNSIGNED_INT, 24);
  for (GLuint a = 0; a < 3; ++a) {
    glVertexArrayAttribBinding(scene_vao_, a, 0);
    glEnableVertexArrayAttrib(scene_vao_, a);
  }
  glCreateVertexArrays(1, &empty_vao_);
  gl_check("creating the frame path");
}

OqFramePath::~OqFramePath() {
  if (scene_vao_) glDeleteVertexArrays(1, &scene_vao_);
  if (empty_vao_) glDeleteVertexArrays(1, &empty_vao_);
}

FrameImage OqFramePath::render(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats) {
  if (camera.width() != width_ || camera.height() != height_)
    throw std::logic_error("OqFramePath: camera resolution differs from the frame path's");
  PassClock& clock = m_.clock_;
  const glm::mat4 vp = view_projection(camera);
  const glm::mat4 inv_vp = glm::inverse(vp);
  const glm::vec3 eye = camera.origin();
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  {
    auto s = clock.scope("gbuffer");
    gbuffer_fbo_.bind();
    gbuffer_fbo_.clear_depth(1.f);
    for (int i = 0; i < 4; ++i) gbuffer_fbo_.clear_color(i, 0.f, 0.f, 0.f, 0.f);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    gbuffer_.use();
    gbuffer_.set("u_view_projection", vp);
    gbuffer_.set("u_eye", eye);
    materials_.bind_base(GL_SHADER_STORAGE_BUFFER, 2);
    glBindVertexArray(scene_vao_);
    if (vertex_count_ > 0) glDrawArrays(GL_TRIANGLES, 0, vertex_count_);
  }
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(empty_vao_);
  depth_.bind_unit(0);
  normal_.bind_unit(1);
  diffuse_.bind_unit(2);
  specular_.bind_unit(3);
  for (const GlShaderProgram* p : {&shading_, &ray_init_, &composite_}) {
    p->set("u_inverse_view_projection", inv_vp);
    p->set("u_size", glm::ivec2(width_, height_));
    p->set("u_eye", eye);
    p->set("u_light", light);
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
    ray_init_.set("u_scene_diagonal", m_.scene_->bounds().diagonal());
    ray_init_.set("u_depth_error", float((double(pose.far) - pose.near) / (double(pose.near) * pose.far) * 0x1p-24));
    ray_init_fbo_.bind();
    ray_init_.use();
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  // The shadow rays, from the textures just written, through the pairing (its own QPH).
  OqMethod::RayType& t = m_.ensure(m_.frame_shadow_, RaySource::Textures, true);
  {
    auto s = clock.scope("upload");
    t.passes->use_ray_textures(shadow_org_, shadow_dir_);
    t.passes->clear_target();
  }
  m_.cast(t);
  {
    auto s = clock.scope("composite");
    glDisable(GL_DEPTH_TEST);
    composite_fbo_.bind();
    composite_.use();
    composite_.set("u_ambient", glm::vec3(0.1f));  // = kAmbient of the CPU shading (bench/shading.hpp)
    composite_.set("u_background", glm::vec3(0.05f, 0.05f, 0.08f));
    glBindVertexArray(empty_vao_);
    depth_.bind_unit(0);
    normal_.bind_unit(1);
    diffuse_.bind_unit(2);
    specular_.bind_unit(3);
    direct_.bind_unit(4);
    t.passes->hit_texture().bind_unit(5);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  FrameImage image;
  {
    auto s = clock.scope("readback");
    image.width = width_;
    image.height = height_;
    image.rgb.resize(std::size_t(width_) * std::size_t(height_) * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(color_.id(), 0, GL_RGB, GL_UNSIGNED_BYTE, GLsizei(image.rgb.size()), image.rgb.data());
  }
  m_.report(t, stats, false);
  gl_check("rendering a frame");
  return image;
}

}  // namespace oq
