// PassClock: the clock follows the context (cpu_finish on llvmpipe), times add up per pass and go
// into FrameStats under the fixed pass names.
#include "renderer/gl/pass_clock.hpp"

#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace oqbench {
namespace {

// Enough per-pixel work that a pass takes measurable time on llvmpipe.
constexpr const char* kBusyFragment = R"(#version 450 core
uniform int iterations;
out vec4 colour;
void main() {
  vec2 z = gl_FragCoord.xy * 1e-3;
  for (int i = 0; i < iterations; ++i) z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + 0.25;
  colour = vec4(z, 0.0, 1.0);
}
)";

TEST(PassClock, ChoosesTheClockFromTheContext) {
  GlContextInfo gpu;
  gpu.timer_queries_trustworthy = true;
  EXPECT_EQ(choose_pass_clock(gpu), PassClockKind::timer_query);
  EXPECT_STREQ(PassClock(gpu).clock_name(), "timer_query");
  GlContextInfo software;
  software.software = true;
  EXPECT_EQ(choose_pass_clock(software), PassClockKind::cpu_finish);
}

TEST(PassClock, LlvmpipePicksCpuFinish) {
  GlContext context("osmesa");
  ASSERT_TRUE(context.info().software) << context.info().renderer;
  EXPECT_FALSE(context.info().timer_queries_trustworthy);
  EXPECT_STREQ(PassClock(context.info()).clock_name(), "cpu_finish");
}

class PassClockTiming : public ::testing::TestWithParam<PassClockKind> {};

TEST_P(PassClockTiming, TimesNamedPassesIntoFrameStats) {
  GlContext context("osmesa");
  test::EmptyVertexArray vao;
  GlTexture2D target(128, 128, TextureFormat::RGBA8);
  GlFramebuffer framebuffer("busy");
  framebuffer.attach_color(0, target);
  framebuffer.check_complete();
  framebuffer.bind();
  GlShaderProgram busy =
      GlShaderProgram::graphics("busy", {GL_VERTEX_SHADER, "fullscreen.vert", test::kFullscreenVertex},
                                {GL_FRAGMENT_SHADER, "busy.frag", kBusyFragment});
  busy.use();

  PassClock clock(GetParam());
  auto draw = [&](int iterations) {
    busy.set("iterations", iterations);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  };
  {
    auto timing = clock.scope("gbuffer");
    draw(2000);
  }
  clock.begin("query");
  draw(1);
  clock.end();
  clock.begin("query");  // a pass may run several times per frame
  draw(1);
  clock.end();
  EXPECT_THROW(clock.end(), GlError);
  clock.begin("shading");
  EXPECT_THROW(clock.begin("composite"), GlError);  // no nesting
  clock.end();

  FrameStats stats;
  stats.pass_ms["upload"] = 1.5;  // measured elsewhere; report() adds, never replaces
  clock.report(stats);
  EXPECT_EQ(stats.clock, pass_clock_name(GetParam()));
  ASSERT_EQ(stats.pass_ms.size(), 4u);
  EXPECT_EQ(stats.pass_ms.at("upload"), 1.5);
  for (const char* pass : {"gbuffer", "query", "shading"}) {
    ASSERT_TRUE(stats.pass_ms.count(pass)) << pass;
    EXPECT_GE(stats.pass_ms.at(pass), 0.0) << pass;
  }
  if (GetParam() == PassClockKind::cpu_finish) {
    // The clock measures the rendering itself: 2000 iterations per pixel take longer than two
    // passes of one iteration, and no pass takes seconds. (llvmpipe's GL_TIME_ELAPSED results
    // are not checked: they are the garbage that makes cpu_finish necessary, ~2e6 ms here.)
    EXPECT_GT(stats.pass_ms.at("gbuffer"), stats.pass_ms.at("query"));
    for (const char* pass : {"gbuffer", "query", "shading"}) EXPECT_LT(stats.pass_ms.at(pass), 10000.0) << pass;
  }
  std::printf("[gl] %s: gbuffer %.3f ms, query %.3f ms, shading %.3f ms\n", stats.clock.c_str(),
              stats.pass_ms.at("gbuffer"), stats.pass_ms.at("query"), stats.pass_ms.at("shading"));
  EXPECT_TRUE(clock.pass_ms().empty()) << "report() resets";
  gl_check("pass clock");
}

INSTANTIATE_TEST_SUITE_P(BothClocks, PassClockTiming,
                         ::testing::Values(PassClockKind::cpu_finish, PassClockKind::timer_query),
                         [](const auto& p) { return std::string(pass_clock_name(p.param)); });

}  // namespace
}  // namespace oqbench
