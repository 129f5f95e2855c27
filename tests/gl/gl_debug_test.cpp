// GL error checking: gl_check at pass boundaries, and the KHR_debug callback of debug contexts that
// stops at the first GL error with the driver's message.
#include "renderer/gl/gl_debug.hpp"
#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace oqbench {
namespace {

constexpr GLenum kBogusTarget = 0x1234;

TEST(GlCheck, ReportsPendingErrorsByNameAndClearsThem) {
  GlContext context(GlContextOptions{"osmesa", 0, /*debug=*/false});
  EXPECT_FALSE(context.info().debug);
  EXPECT_NO_THROW(gl_check("nothing yet"));
  glBindBuffer(kBogusTarget, 0);
  try {
    gl_check("binding a bogus target");
    FAIL() << "expected GlError";
  } catch (const GlError& e) {
    EXPECT_STREQ(e.what(), "GL error GL_INVALID_ENUM after binding a bogus target");
  }
  glBindTexture(GL_TEXTURE_2D, 0xFFFFFF);  // never created
  EXPECT_THROW(gl_check("binding an unknown texture"), GlError);
  EXPECT_NO_THROW(gl_check("the errors were consumed"));
  EXPECT_EQ(gl_enum_name(0xBEEF), "0xBEEF");
}

TEST(GlDebugDeathTest, DebugContextAbortsAtTheFirstGlError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        GlContext context(GlContextOptions{"osmesa", 0, /*debug=*/true});
        if (!context.info().debug) std::abort();  // (would not match the expected message)
        glBindBuffer(kBogusTarget, 0);
        std::fprintf(stderr, "the error went unnoticed\n");
        std::exit(0);
      },
      "GL error \\(KHR_debug, api, id [0-9]+\\): .*glBindBuffer");
}

TEST(GlDebugDeathTest, EglDebugContextAbortsToo) {
  std::string why;
  if (!test::try_context("egl", &why, /*debug=*/false)) GTEST_SKIP() << why;
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        GlContext context(GlContextOptions{"egl", 0, /*debug=*/true});
        GLint flags = 0;
        glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
        if (!(flags & GL_CONTEXT_FLAG_DEBUG_BIT)) std::abort();  // must be a debug context
        glBindBuffer(kBogusTarget, 0);
        std::exit(0);
      },
      "GL error \\(KHR_debug, api, id [0-9]+\\): .*glBindBuffer");
}

// Debug builds check every call by default; correct GL passes quietly through the callback.
TEST(GlDebug, DefaultFollowsTheBuildType) {
  GlContext context("osmesa");
  EXPECT_EQ(context.info().debug, gl_debug_build());
  GLuint buffer = 0;
  glCreateBuffers(1, &buffer);
  glNamedBufferData(buffer, 64, nullptr, GL_STATIC_DRAW);
  glDeleteBuffers(1, &buffer);
  EXPECT_NO_THROW(gl_check("valid calls"));
}

}  // namespace
}  // namespace oqbench
