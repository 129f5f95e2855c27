// Context creation on every backend, the backend choice and its error messages.
#include "renderer/gl/gl_context.hpp"
#include "gl/gl_test_support.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/gl/gl_error.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace oqbench {
namespace {

void expect_usable(const GlContext& context, const std::string& backend) {
  const GlContextInfo& info = context.info();
  EXPECT_EQ(info.backend, backend);
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_FALSE(info.vendor.empty());
  EXPECT_NE(info.version.find("4."), std::string::npos) << info.version;
  EXPECT_FALSE(info.glsl_version.empty());
  EXPECT_EQ(info.debug, gl_debug_build());
  // A software renderer never claims trustworthy timer queries.
  if (info.software) {
    EXPECT_FALSE(info.timer_queries_trustworthy);
  }
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 45);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  std::printf("[gl] %-10s %s | %s | %s | GLSL %s%s%s\n", backend.c_str(), info.vendor.c_str(), info.renderer.c_str(),
              info.version.c_str(), info.glsl_version.c_str(), info.device.empty() ? "" : " | ", info.device.c_str());
}

// A failure names the tried backend and says why, on one line.
void expect_clear_failure(const std::string& message, const std::string& backend) {
  EXPECT_EQ(message.find("no usable OpenGL 4.5 core context: " + backend + ": "), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_GT(message.size(), 40u + backend.size()) << message;
}

TEST(GlContext, OsMesaCreatesACoreContext) {
  GlContext context("osmesa");
  expect_usable(context, "osmesa");
  EXPECT_TRUE(context.info().software);
}

TEST(GlContext, EglSurfacelessWorksOrSaysWhy) {
  std::string why;
  if (auto context = test::try_context("egl", &why)) {
    expect_usable(*context, "egl");
    EXPECT_TRUE(context->info().device.empty());
  } else {
    expect_clear_failure(why, "egl");
    std::printf("[gl] egl unavailable here: %s\n", why.c_str());
  }
}

TEST(GlContext, EglDevicePlatformWorksOrSaysWhy) {
  std::string why;
  if (auto context = test::try_context("egl-device", &why)) {
    expect_usable(*context, "egl-device");
    EXPECT_EQ(context->info().device.rfind("device 0 of ", 0), 0u) << context->info().device;
  } else {
    // A machine without EGL devices: the message must say what is missing.
    expect_clear_failure(why, "egl-device");
    std::printf("[gl] egl-device unavailable here: %s\n", why.c_str());
  }
}

TEST(GlContext, EglDeviceIndexOutOfRangeIsReported) {
  try {
    GlContext context(GlContextOptions{"egl-device", 1000, std::nullopt});
    FAIL() << "device 1000 should not exist";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    expect_clear_failure(message, "egl-device");
    // Either the index is reported out of range, or the platform itself is missing.
    const bool names_index = message.find("device index 1000 out of range") != std::string::npos;
    const bool no_platform = message.find("EGL_EXT_") != std::string::npos ||
                             message.find("libEGL") != std::string::npos ||
                             message.find("no EGL devices") != std::string::npos;
    EXPECT_TRUE(names_index || no_platform) << message;
  }
}

// Device -1 (what "auto" falls back to when surfaceless EGL is software): a GPU, or a clear "no".
TEST(GlContext, FirstHardwareDeviceIsHardwareOrSaysSo) {
  try {
    GlContext context(GlContextOptions{"egl-device", -1, std::nullopt});
    EXPECT_FALSE(context.info().software) << context.info().renderer;
    expect_usable(context, "egl-device");
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    expect_clear_failure(message, "egl-device");
    const bool no_hardware = message.find("EGL devices is hardware") != std::string::npos;
    const bool no_platform = message.find("EGL_EXT_") != std::string::npos ||
                             message.find("libEGL") != std::string::npos ||
                             message.find("no EGL devices") != std::string::npos;
    EXPECT_TRUE(no_hardware || no_platform) << message;
    std::printf("[gl] %s\n", message.c_str());
  }
}

TEST(GlContext, AutoPicksAWorkingBackend) {
  GlContext context;  // "auto"
  const std::string backend = context.info().backend;
  EXPECT_TRUE(backend == "egl" || backend == "egl-device" || backend == "osmesa") << backend;
  expect_usable(context, backend);
}

TEST(GlContext, UnknownBackendIsAnInputError) {
  try {
    GlContext context("vulkan");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown GL backend 'vulkan' (expected auto, egl, egl-device or osmesa)");
  }
  EXPECT_TRUE(is_gl_backend_name("egl-device"));
  EXPECT_FALSE(is_gl_backend_name("EGL"));
}

}  // namespace
}  // namespace oqbench
