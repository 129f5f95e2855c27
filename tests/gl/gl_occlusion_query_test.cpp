// Occlusion queries count what passes: discarded fragments and depth-failed fragments do not.
#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_query_pool.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace oqbench {
namespace {

constexpr int kWidth = 40;
constexpr int kHeight = 24;

// Keeps the pixels with x >= keep_from_x at depth `depth`, discards the rest (the query pass's
// "discard on a miss").
constexpr const char* kDiscardFragment = R"(#version 450 core
uniform int keep_from_x;
uniform float depth;
void main() {
  if (int(gl_FragCoord.x) < keep_from_x) discard;
  gl_FragDepth = depth;
}
)";

class OcclusionQueries : public ::testing::Test {
 protected:
  void SetUp() override {
    framebuffer_.attach_depth(depth_);
    framebuffer_.check_complete();
    framebuffer_.clear_depth(1.0f);
    framebuffer_.bind({});  // depth only, as the query pass
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_FALSE);  // queries must not change the depth buffer
    program_.use();
  }
  void draw(int keep_from_x, float depth) {
    program_.set("keep_from_x", keep_from_x);
    program_.set("depth", depth);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  GlContext context_{"osmesa"};
  test::EmptyVertexArray vao_;
  GlTexture2D depth_{kWidth, kHeight, TextureFormat::Depth32F};
  GlFramebuffer framebuffer_{"occlusion"};
  GlShaderProgram program_ =
      GlShaderProgram::graphics("discard", {GL_VERTEX_SHADER, "fullscreen.vert", test::kFullscreenVertex},
                                {GL_FRAGMENT_SHADER, "discard.frag", kDiscardFragment});
};

TEST_F(OcclusionQueries, SamplesPassedCountsTheKeptHalf) {
  GlQueryPool pool(GL_SAMPLES_PASSED);
  const GLuint q = pool.begin_new();
  draw(kWidth / 2, 0.5f);
  pool.end();
  EXPECT_EQ(GlQueryPool::result(q), std::uint64_t(kWidth / 2 * kHeight));
  EXPECT_TRUE(GlQueryPool::available(q));
  gl_check("samples passed");
}

TEST_F(OcclusionQueries, AnySamplesPassedIsZeroOrOne) {
  GlQueryPool pool(GL_ANY_SAMPLES_PASSED);
  const GLuint visible = pool.begin_new();
  draw(kWidth - 1, 0.5f);  // one column survives
  pool.end();
  const GLuint hidden = pool.begin_new();
  draw(kWidth, 0.5f);  // everything discarded
  pool.end();
  EXPECT_EQ(GlQueryPool::result(visible), 1u);
  EXPECT_EQ(GlQueryPool::result(hidden), 0u);
}

TEST_F(OcclusionQueries, DepthFailedFragmentsDoNotCount) {
  // An occluder on the left 10 columns at depth 0.25 (written with the depth mask on).
  glDepthMask(GL_TRUE);
  draw(kWidth - 10, 0.25f);
  glDepthMask(GL_FALSE);
  GlQueryPool pool(GL_SAMPLES_PASSED);
  const GLuint behind = pool.begin_new();
  draw(0, 0.5f);  // full screen behind the occluder
  pool.end();
  const GLuint in_front = pool.begin_new();
  draw(0, 0.1f);
  pool.end();
  EXPECT_EQ(GlQueryPool::result(behind), std::uint64_t((kWidth - 10) * kHeight));
  EXPECT_EQ(GlQueryPool::result(in_front), std::uint64_t(kWidth * kHeight));
}

// A batch larger than one block of the pool, results read after the whole batch is issued (the OQ
// method's QueryQueue), then the objects recycled for a second batch.
TEST_F(OcclusionQueries, BatchedQueriesFromThePool) {
  GlQueryPool pool(GL_SAMPLES_PASSED);
  for (int round = 0; round < 2; ++round) {
    std::vector<GLuint> queries;
    for (int i = 0; i < 300; ++i) {
      queries.push_back(pool.begin_new());
      draw(i % (kWidth + 1), 0.5f);
      pool.end();
    }
    glFinish();
    for (int i = 0; i < 300; ++i) {
      const auto result = GlQueryPool::try_result(queries[std::size_t(i)]);
      ASSERT_TRUE(result.has_value()) << "query " << i << " not available after glFinish";
      EXPECT_EQ(*result, std::uint64_t((kWidth - i % (kWidth + 1)) * kHeight)) << "query " << i;
      pool.release(queries[std::size_t(i)]);
    }
    EXPECT_EQ(pool.in_use(), 0u);
    EXPECT_EQ(pool.created(), 512u);  // two blocks, reused in the second round
  }
  gl_check("batched queries");
}

}  // namespace
}  // namespace oqbench
