// EGL and OSMesa must give identical images: the same non-trivial scene (a few hundred random
// triangles, each fragment intersecting the pixel's ray with a sphere and writing its own depth)
// rendered on both and compared bit for bit.
#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_readback.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <set>
#include <vector>

namespace oqbench {
namespace {

constexpr int kWidth = 96;
constexpr int kHeight = 64;
constexpr int kTriangles = 300;

constexpr const char* kSceneVertex = R"(#version 450 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
void main() { gl_Position = view_projection * vec4(position, 1.0); }
)";

// Each triangle carries a sphere; the fragment casts the pixel's ray from the eye, discards on a
// miss and otherwise writes the shaded normal, the hit distance and the hit's own depth.
constexpr const char* kSceneFragment = R"(#version 450 core
layout(std430, binding = 0) readonly buffer Spheres { vec4 spheres[]; };
uniform mat4 view_projection;
uniform mat4 inverse_view_projection;
uniform vec3 eye;
uniform vec2 viewport;
layout(location = 0) out vec4 colour;
layout(location = 1) out uint triangle_id;
void main() {
  vec2 ndc = gl_FragCoord.xy / viewport * 2.0 - 1.0;
  vec4 far_point = inverse_view_projection * vec4(ndc, 1.0, 1.0);
  vec3 dir = normalize(far_point.xyz / far_point.w - eye);
  vec4 s = spheres[gl_PrimitiveID];
  vec3 oc = eye - s.xyz;
  float b = dot(oc, dir);
  float c = dot(oc, oc) - s.w * s.w;
  float disc = b * b - c;
  if (disc < 0.0) discard;
  float t = -b - sqrt(disc);
  if (t < 0.0) discard;
  vec3 hit = eye + t * dir;
  vec3 n = normalize(hit - s.xyz);
  float lambert = max(dot(n, normalize(vec3(0.4, 0.7, 0.6))), 0.0);
  colour = vec4(n * 0.5 + 0.5, t) * vec4(vec3(0.2 + 0.8 * lambert), 1.0);
  triangle_id = uint(gl_PrimitiveID) + 1u;
  vec4 clip = view_projection * vec4(hit, 1.0);
  gl_FragDepth = clip.z / clip.w * 0.5 + 0.5;
}
)";

struct SceneImages {
  std::vector<float> colour;
  std::vector<std::uint32_t> ids;
  std::vector<float> depth;
};

SceneImages render_sphere_scene(GlContext& context) {
  context.make_current();
  // The same pseudo-random scene on every backend (std::mt19937 is fully specified).
  std::mt19937 rng(20140601u);
  std::uniform_real_distribution<float> coord(-2.0f, 2.0f);
  std::uniform_real_distribution<float> radius(0.15f, 0.6f);
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> spheres;
  for (int i = 0; i < kTriangles; ++i) {
    const glm::vec3 a(coord(rng), coord(rng), coord(rng));
    const glm::vec3 b = a + 0.6f * glm::vec3(coord(rng), coord(rng), coord(rng));
    const glm::vec3 c = a + 0.6f * glm::vec3(coord(rng), coord(rng), coord(rng));
    positions.insert(positions.end(), {a, b, c});
    spheres.emplace_back((a + b + c) / 3.0f, radius(rng));
  }
  GlBuffer vertices = GlBuffer::from(positions);
  GlBuffer sphere_buffer = GlBuffer::from(spheres);

  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  glVertexArrayVertexBuffer(vao, 0, vertices.id(), 0, sizeof(glm::vec3));
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);

  GlTexture2D colour(kWidth, kHeight, TextureFormat::RGBA32F);
  GlTexture2D ids(kWidth, kHeight, TextureFormat::R32UI);
  GlTexture2D depth(kWidth, kHeight, TextureFormat::Depth32F);
  GlFramebuffer framebuffer("sphere_scene");
  framebuffer.attach_color(0, colour);
  framebuffer.attach_color(1, ids);
  framebuffer.attach_depth(depth);
  framebuffer.check_complete();
  framebuffer.clear_color(0, glm::vec4(0.0f));
  framebuffer.clear_color(1, glm::uvec4(0u));
  framebuffer.clear_depth(1.0f);

  GlShaderProgram program =
      GlShaderProgram::graphics("sphere_scene", {GL_VERTEX_SHADER, "sphere_scene.vert", kSceneVertex},
                                {GL_FRAGMENT_SHADER, "sphere_scene.frag", kSceneFragment});
  const glm::vec3 eye(0.3f, 0.5f, 6.0f);
  const glm::mat4 view_projection = glm::perspective(glm::radians(55.0f), float(kWidth) / float(kHeight), 0.5f, 20.0f) *
                                    glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  program.set("view_projection", view_projection);
  program.set("inverse_view_projection", glm::inverse(view_projection));
  program.set("eye", eye);
  program.set("viewport", glm::vec2(kWidth, kHeight));

  framebuffer.bind();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  program.use();
  sphere_buffer.bind_base(GL_SHADER_STORAGE_BUFFER, 0);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3 * kTriangles);
  gl_check("sphere scene draw");

  SceneImages images{read_texture<float>(colour), read_texture<std::uint32_t>(ids), read_texture<float>(depth)};
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vao);
  GlFramebuffer::unbind();
  gl_check("sphere scene read-back");
  return images;
}

std::size_t count_differences(const void* a, const void* b, std::size_t count, std::size_t size) {
  std::size_t differences = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (std::memcmp(static_cast<const char*>(a) + i * size, static_cast<const char*>(b) + i * size, size) != 0)
      ++differences;
  return differences;
}

TEST(GlIdenticalImages, EglAndOsMesaRenderTheSameBits) {
  std::string why;
  auto egl = test::try_context("egl", &why);
  if (!egl) egl = test::try_context("egl-device", &why);
  if (!egl) GTEST_SKIP() << "no EGL context here: " << why;
  const SceneImages from_egl = render_sphere_scene(*egl);
  const std::string egl_backend = egl->info().backend;
  egl.reset();

  GlContext osmesa("osmesa");
  const SceneImages from_osmesa = render_sphere_scene(osmesa);

  // The scene is not trivial: a good part of the image is covered, by many triangles.
  std::set<std::uint32_t> distinct(from_egl.ids.begin(), from_egl.ids.end());
  std::size_t covered = 0;
  for (std::uint32_t id : from_egl.ids) covered += id != 0;
  EXPECT_GT(covered, std::size_t(kWidth * kHeight / 5));
  EXPECT_GT(distinct.size(), 40u);

  ASSERT_EQ(from_egl.colour.size(), from_osmesa.colour.size());
  ASSERT_EQ(from_egl.ids.size(), from_osmesa.ids.size());
  ASSERT_EQ(from_egl.depth.size(), from_osmesa.depth.size());
  EXPECT_EQ(count_differences(from_egl.colour.data(), from_osmesa.colour.data(), from_egl.colour.size() / 4,
                              4 * sizeof(float)),
            0u)
      << "colour pixels differ between " << egl_backend << " and osmesa";
  EXPECT_EQ(count_differences(from_egl.ids.data(), from_osmesa.ids.data(), from_egl.ids.size(), sizeof(std::uint32_t)),
            0u)
      << "triangle ids differ between " << egl_backend << " and osmesa";
  EXPECT_EQ(count_differences(from_egl.depth.data(), from_osmesa.depth.data(), from_egl.depth.size(), sizeof(float)),
            0u)
      << "depths differ between " << egl_backend << " and osmesa";
}

// The images mean what they should: at every covered pixel (read back bottom-up, pixel centre at
// gl_FragCoord) the stored hit distance is the CPU's ray/sphere distance for the stored triangle.
TEST(GlIdenticalImages, HitDistancesMatchTheCpu) {
  GlContext context("osmesa");
  const SceneImages images = render_sphere_scene(context);
  std::mt19937 rng(20140601u);  // the scene again, as render_sphere_scene builds it
  std::uniform_real_distribution<float> coord(-2.0f, 2.0f);
  std::uniform_real_distribution<float> radius(0.15f, 0.6f);
  std::vector<glm::dvec4> spheres;
  for (int i = 0; i < kTriangles; ++i) {
    const glm::vec3 a(coord(rng), coord(rng), coord(rng));
    const glm::vec3 b = a + 0.6f * glm::vec3(coord(rng), coord(rng), coord(rng));
    const glm::vec3 c = a + 0.6f * glm::vec3(coord(rng), coord(rng), coord(rng));
    spheres.emplace_back(glm::dvec3((a + b + c) / 3.0f), double(radius(rng)));
  }
  const glm::dvec3 eye(0.3, 0.5, 6.0);
  const glm::dmat4 inverse_vp = glm::inverse(glm::perspective(glm::radians(55.0), double(kWidth) / kHeight, 0.5, 20.0) *
                                             glm::lookAt(eye, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0)));
  int checked = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t pixel = std::size_t(y) * kWidth + std::size_t(x);
      const std::uint32_t id = images.ids[pixel];
      if (id == 0) continue;
      ASSERT_LE(id, std::uint32_t(kTriangles));
      const glm::dvec2 ndc((x + 0.5) / kWidth * 2.0 - 1.0, (y + 0.5) / kHeight * 2.0 - 1.0);
      const glm::dvec4 far_point = inverse_vp * glm::dvec4(ndc, 1.0, 1.0);
      const glm::dvec3 dir = glm::normalize(glm::dvec3(far_point) / far_point.w - eye);
      const glm::dvec4 s = spheres[id - 1];
      const glm::dvec3 oc = eye - glm::dvec3(s);
      const double b = glm::dot(oc, dir);
      const double disc = b * b - (glm::dot(oc, oc) - s.w * s.w);
      ASSERT_GE(disc, -1e-3) << "pixel " << x << "," << y << " id " << id;
      const double t = -b - std::sqrt(std::max(disc, 0.0));
      EXPECT_NEAR(images.colour[4 * pixel + 3], t, 2e-3 * t) << "pixel " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, kWidth * kHeight / 5);
}

}  // namespace
}  // namespace oqbench
