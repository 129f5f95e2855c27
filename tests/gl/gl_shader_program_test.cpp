// Shader programs: the #define prelude, compile/link errors that name the shader, uniforms, compute.
#include "renderer/gl/gl_shader_program.hpp"

#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace oqbench {
namespace {

TEST(InjectPrelude, GoesRightAfterTheVersionLineAndKeepsLineNumbers) {
  const std::string out =
      inject_prelude("a.glsl", "// header comment\n#version 450 core\nvoid main() {}\n", "#define A 1\n#define B 2\n");
  EXPECT_EQ(out, "// header comment\n#version 450 core\n#define A 1\n#define B 2\n#line 3\nvoid main() {}\n");
  EXPECT_EQ(inject_prelude("b.glsl", "#version 450", ""), "#version 450\n#line 2\n");
  try {
    inject_prelude("noversion.frag.glsl", "void main() {}\n", "");
    FAIL() << "expected GlError";
  } catch (const GlError& e) {
    EXPECT_STREQ(e.what(), "shader 'noversion.frag.glsl' has no #version line");
  }
}

TEST(ShaderDefines, WritesIntegersFloatsAndOverrides) {
  ShaderDefines d;
  d.set("MAX_LEAF", 8LL).set("EPS", 1e-4).set("ONE", 1.0).set("FLAG").set("MAX_LEAF", 16LL);
  EXPECT_EQ(d.text(), "#define MAX_LEAF 16\n#define EPS 0.0001\n#define ONE 1.0\n#define FLAG 1\n");
  EXPECT_THROW(d.set("BAD", 1.0 / 0.0), GlError);
}

class ShaderProgramTest : public ::testing::Test {
 protected:
  GlContext context_{"osmesa"};
};

TEST_F(ShaderProgramTest, CompileErrorNamesTheShaderAndTheLine) {
  const char* broken = "#version 450 core\nout vec4 c;\nvoid main() { c = vec4(undefined_name); }\n";
  try {
    ShaderDefines defines;
    defines.set("X", 1LL).set("Y", 2LL);  // the prelude must not shift the reported line
    GlShaderProgram::graphics("pair_query", {GL_VERTEX_SHADER, "fullscreen.vert", test::kFullscreenVertex},
                              {GL_FRAGMENT_SHADER, "broken.frag.glsl", broken}, defines);
    FAIL() << "expected GlError";
  } catch (const GlError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("fragment shader 'broken.frag.glsl' of program 'pair_query' failed to "
                           "compile: "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("undefined_name"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    // Mesa writes "0:3(<column>): error: ..."; other drivers differ, so check only on Mesa.
    if (context_.info().vendor.find("Mesa") != std::string::npos) {
      EXPECT_NE(message.find("0:3("), std::string::npos) << message;
    }
    std::printf("[gl] %s\n", message.c_str());
  }
}

TEST_F(ShaderProgramTest, LinkErrorNamesTheProgram) {
  // The fragment shader reads a varying no vertex shader writes.
  const char* fragment =
      "#version 450 core\nin vec3 never_written;\nout vec4 c;\n"
      "void main() { c = vec4(never_written, 1.0); }\n";
  const char* vertex =
      "#version 450 core\nout vec2 something_else;\n"
      "void main() { something_else = vec2(0.0); gl_Position = vec4(0.0); }\n";
  try {
    GlShaderProgram::graphics("mismatch", {GL_VERTEX_SHADER, "m.vert", vertex},
                              {GL_FRAGMENT_SHADER, "m.frag", fragment});
    FAIL() << "expected GlError";
  } catch (const GlError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find("program 'mismatch' (m.vert, m.frag) failed to link: "), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST_F(ShaderProgramTest, ComputeShaderWithDefinesAndUniformsWritesAnSsbo) {
  const char* source = R"(#version 450 core
layout(local_size_x = GROUP) in;
layout(std430, binding = 0) buffer Data { uint values[]; };
uniform uint count;
uniform uint add;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < count) values[i] = values[i] * SCALE + add;
}
)";
  ShaderDefines defines;
  defines.set("GROUP", 64LL).set("SCALE", "3u");
  GlShaderProgram program = GlShaderProgram::compute("scale", {GL_COMPUTE_SHADER, "scale.comp.glsl", source}, defines);
  std::vector<std::uint32_t> values(1000);
  std::iota(values.begin(), values.end(), 0u);
  GlBuffer buffer = GlBuffer::from(values, GL_DYNAMIC_COPY);
  buffer.bind_base(GL_SHADER_STORAGE_BUFFER, 0);
  EXPECT_TRUE(program.has_uniform("count"));
  EXPECT_FALSE(program.has_uniform("no_such_uniform"));
  program.set("count", 1000u);
  program.set("add", 7u);
  program.set("no_such_uniform", 1.0f);  // ignored, as GL does for location -1
  program.dispatch_covering(1000);       // 16 groups of 64
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  const std::vector<std::uint32_t> out = buffer.download_as<std::uint32_t>();
  ASSERT_EQ(out.size(), 1000u);
  for (std::uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(out[i], 3 * i + 7) << i;
  gl_check("compute");
}

}  // namespace
}  // namespace oqbench
