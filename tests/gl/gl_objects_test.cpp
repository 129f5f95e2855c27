// Buffers, textures of every format, framebuffers and read-back.
#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_readback.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace oqbench {
namespace {

class GlObjects : public ::testing::Test {
 protected:
  GlContext context_{"osmesa"};
};

// GL_OUT_OF_MEMORY is an error naming the buffer (and, in debug builds, not an abort in the
// KHR_debug callback); the context works on afterwards.
TEST_F(GlObjects, OutOfMemoryNamesTheBuffer) {
  GlBuffer giant;
  giant.set_label("test giant");
  const std::size_t bytes = std::size_t(1) << 46;  // 64 TiB
  try {
    giant.allocate(bytes);
    FAIL() << "a 64 TiB buffer was allocated";
  } catch (const GlError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("GL out of memory: cannot allocate the buffer 'test giant' (70368744177664 "
                                          "bytes, 67108864.0 MiB; GPU memory held by oqbench: ",
                                          0),
              0u)
        << e.what();
  }
  EXPECT_EQ(giant.size(), 0u);
  giant.allocate(64);
  EXPECT_EQ(giant.size(), 64u);
  gl_check("after the failed allocation");
}

// A texture whose storage GL refuses names the texture.
TEST_F(GlObjects, RefusedTextureStorageNamesTheTexture) {
  try {
    GlTexture2D bad(4, 4, TextureFormat::RGBA8, "test levels", 9);  // a 4x4 texture has 3 levels
    FAIL() << "9 levels of a 4x4 texture were allocated";
  } catch (const GlError& e) {
    EXPECT_STREQ(e.what(), "GL error GL_INVALID_OPERATION while allocating the 4x4 RGBA8 texture 'test levels'");
  }
  GlTexture2D good(4, 4, TextureFormat::RGBA8, "test levels", 3);
  EXPECT_NE(good.id(), 0u);
  gl_check("after the refused texture");
}

TEST_F(GlObjects, BufferRoundTripAndBounds) {
  const std::vector<float> data = {1.0f, 2.5f, -3.0f, 4.0f};
  GlBuffer buffer = GlBuffer::from(data, GL_DYNAMIC_DRAW);
  EXPECT_EQ(buffer.size(), 16u);
  EXPECT_EQ(buffer.download_as<float>(), data);
  buffer.upload(std::vector<float>{9.0f}, sizeof(float) * 2);
  EXPECT_EQ(buffer.download_as<float>(1, 3), (std::vector<float>{2.5f, 9.0f, 4.0f}));
  EXPECT_THROW(buffer.upload(data, 4), GlError);  // 16 bytes at 4 overflow
  EXPECT_THROW(buffer.bind_range(GL_SHADER_STORAGE_BUFFER, 0, 8, 16), GlError);
  EXPECT_FALSE(buffer.reserve(8));
  EXPECT_TRUE(buffer.reserve(64));
  EXPECT_EQ(buffer.size(), 64u);
  buffer.clear_to_zero();
  EXPECT_EQ(buffer.download_as<std::uint32_t>(), std::vector<std::uint32_t>(16, 0u));
  GlBuffer moved = std::move(buffer);
  EXPECT_FALSE(buffer);
  EXPECT_TRUE(moved);
  gl_check("buffers");
}

// Every format uploads and reads back unchanged (values exactly representable in the format).
template <class T>
void expect_round_trip(TextureFormat format, const std::vector<T>& texels, int width, int height) {
  GlTexture2D texture(width, height, format);
  texture.upload(texels.data(), texels.size() * sizeof(T));
  EXPECT_EQ(read_texture<T>(texture), texels) << texture_format_info(format).name;
}

TEST_F(GlObjects, TextureFormatsRoundTrip) {
  const int w = 5, h = 3;
  auto ramp = [&](int channels, float scale) {
    std::vector<float> v(std::size_t(w * h * channels));
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i) * scale - 4.0f;
    return v;
  };
  for (TextureFormat f : {TextureFormat::R16F, TextureFormat::R32F}) expect_round_trip(f, ramp(1, 0.5f), w, h);
  for (TextureFormat f : {TextureFormat::RG16F, TextureFormat::RG32F}) expect_round_trip(f, ramp(2, 0.25f), w, h);
  for (TextureFormat f : {TextureFormat::RGB16F, TextureFormat::RGB32F}) expect_round_trip(f, ramp(3, 0.125f), w, h);
  for (TextureFormat f : {TextureFormat::RGBA16F, TextureFormat::RGBA32F}) expect_round_trip(f, ramp(4, 0.5f), w, h);
  std::vector<std::uint8_t> bytes(std::size_t(w * h * 4));
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(i * 7);
  expect_round_trip(TextureFormat::RGBA8, bytes, w, h);
  std::vector<std::uint32_t> ids(std::size_t(w * h));
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 0xFFFFFFF0u + std::uint32_t(i % 16);
  expect_round_trip(TextureFormat::R32UI, ids, w, h);
  std::vector<std::int32_t> signed_ids(std::size_t(w * h));
  for (std::size_t i = 0; i < signed_ids.size(); ++i) signed_ids[i] = -int(i) * 1000;
  expect_round_trip(TextureFormat::R32I, signed_ids, w, h);
  std::vector<float> depths(std::size_t(w * h));
  for (std::size_t i = 0; i < depths.size(); ++i) depths[i] = float(i) / 16.0f;
  expect_round_trip(TextureFormat::Depth32F, depths, w, h);
  {  // 24-bit fixed point: within one step of 2^-24
    GlTexture2D depth24(w, h, TextureFormat::Depth24);
    depth24.upload(depths.data(), depths.size() * sizeof(float));
    const std::vector<float> back = read_texture<float>(depth24);
    ASSERT_EQ(back.size(), depths.size());
    for (std::size_t i = 0; i < back.size(); ++i) EXPECT_NEAR(back[i], depths[i], 1.0 / (1 << 24));
  }

  GlTexture2D wrong(w, h, TextureFormat::R32UI);
  EXPECT_THROW(read_texture<float>(wrong), GlError);
  EXPECT_THROW(wrong.upload(ids.data(), 4), GlError);
  gl_check("texture formats");
}

TEST_F(GlObjects, ReadBackRowOrder) {
  GlTexture2D texture(2, 3, TextureFormat::R32F);
  const std::vector<float> rows = {0, 1, 10, 11, 20, 21};  // row 0 (bottom) first
  texture.upload(rows.data(), rows.size() * sizeof(float));
  EXPECT_EQ(read_texture<float>(texture, RowOrder::bottom_up), rows);
  EXPECT_EQ(read_texture<float>(texture, RowOrder::top_down), (std::vector<float>{20, 21, 10, 11, 0, 1}));
}

TEST_F(GlObjects, FramebufferWithSeveralOutputs) {
  const char* fragment = R"(#version 450 core
layout(location = 0) out vec4 colour;
layout(location = 1) out uint id;
layout(location = 2) out vec2 normal;
void main() {
  colour = vec4(gl_FragCoord.xy, 0.5, 1.0);
  id = uint(gl_FragCoord.x) + 100u * uint(gl_FragCoord.y);
  normal = vec2(0.25, -0.5);
  gl_FragDepth = 0.75;
}
)";
  const int w = 7, h = 4;
  GlTexture2D colour(w, h, TextureFormat::RGBA32F), id(w, h, TextureFormat::R32UI), normal(w, h, TextureFormat::RG16F),
      depth(w, h, TextureFormat::Depth24);
  GlFramebuffer framebuffer("gbuffer");
  framebuffer.attach_color(0, colour);
  framebuffer.attach_color(1, id);
  framebuffer.attach_color(2, normal);
  framebuffer.attach_depth(depth);
  framebuffer.check_complete();
  EXPECT_EQ(framebuffer.width(), w);
  EXPECT_EQ(framebuffer.height(), h);
  framebuffer.clear_depth(1.0f);
  framebuffer.bind();
  glEnable(GL_DEPTH_TEST);
  test::EmptyVertexArray vao;
  GlShaderProgram program =
      GlShaderProgram::graphics("gbuffer", {GL_VERTEX_SHADER, "fullscreen.vert", test::kFullscreenVertex},
                                {GL_FRAGMENT_SHADER, "gbuffer.frag", fragment});
  program.use();
  glDrawArrays(GL_TRIANGLES, 0, 3);
  const auto colours = read_color_attachment<float>(framebuffer, 0);
  const auto ids = read_color_attachment<std::uint32_t>(framebuffer, 1);
  const auto normals = read_color_attachment<float>(framebuffer, 2);
  const auto depths = read_depth_attachment<float>(framebuffer);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y * w + x);
      EXPECT_EQ(colours[4 * p], x + 0.5f);
      EXPECT_EQ(colours[4 * p + 1], y + 0.5f);
      EXPECT_EQ(ids[p], std::uint32_t(x + 100 * y));
      EXPECT_EQ(normals[2 * p], 0.25f);
      EXPECT_EQ(normals[2 * p + 1], -0.5f);
      EXPECT_NEAR(depths[p], 0.75f, 1e-6f);
    }
  }
  // Clearing addresses attachments, not draw-buffer slots: clear attachment 1 only.
  framebuffer.bind({1});
  framebuffer.clear_color(1, glm::uvec4(42, 0, 0, 0));
  framebuffer.clear_color(2, glm::vec4(1.0f, 2.0f, 0.0f, 0.0f));
  EXPECT_EQ(read_color_attachment<std::uint32_t>(framebuffer, 1), std::vector<std::uint32_t>(std::size_t(w * h), 42u));
  EXPECT_EQ(read_color_attachment<float>(framebuffer, 2)[1], 2.0f);
  EXPECT_THROW(framebuffer.clear_color(1, glm::vec4(0.f)), GlError);  // integer attachment
  EXPECT_THROW(framebuffer.clear_color(2, glm::uvec4(0u)), GlError);  // float attachment
  EXPECT_THROW(framebuffer.clear_color(2, glm::ivec4(-1)), GlError);
  EXPECT_THROW(read_color_attachment<float>(framebuffer, 5), GlError);
  gl_check("framebuffer");
}

TEST_F(GlObjects, FramebufferErrorsNameTheFramebuffer) {
  GlFramebuffer empty("shadow_rays");
  try {
    empty.check_complete();
    FAIL() << "an attachment-less framebuffer is incomplete";
  } catch (const GlError& e) {
    EXPECT_STREQ(e.what(),
                 "framebuffer 'shadow_rays' incomplete: "
                 "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT (attachments: none)");
  }
  GlTexture2D a(8, 8, TextureFormat::RGBA8), b(4, 4, TextureFormat::RGBA8), d(8, 8, TextureFormat::Depth32F);
  empty.attach_color(0, a);
  EXPECT_THROW(empty.attach_color(1, b), GlError);  // size mismatch
  EXPECT_THROW(empty.attach_color(1, d), GlError);  // depth as colour
  EXPECT_THROW(empty.attach_depth(a), GlError);     // colour as depth
  EXPECT_NO_THROW(a.bind_image(0, GL_READ_ONLY));
  EXPECT_THROW(d.bind_image(0, GL_READ_ONLY), GlError);
  gl_check("bind_image");
}

// RGB32F is not a required colour-renderable format: report whether this driver renders to it
// (the OQ passes use RGBA32F for ray origins/directions where they render them).
TEST_F(GlObjects, Rgb32fRenderability) {
  GlTexture2D rgb(4, 4, TextureFormat::RGB32F);
  GlFramebuffer framebuffer("rgb32f");
  framebuffer.attach_color(0, rgb);
  bool complete = true;
  try {
    framebuffer.check_complete();
  } catch (const GlError& e) {
    complete = false;
    EXPECT_NE(std::string(e.what()).find("colour0=RGB32F"), std::string::npos) << e.what();
  }
  std::printf("[gl] RGB32F colour attachment on %s: %s\n", context_.info().renderer.c_str(),
              complete ? "complete" : "incomplete");
  EXPECT_THROW(rgb.bind_image(0, GL_WRITE_ONLY), GlError);
  gl_check("rgb32f");
}

}  // namespace
}  // namespace oqbench
