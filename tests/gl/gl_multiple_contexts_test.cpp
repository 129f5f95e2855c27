// Several contexts in one process: one after another (as the tests and a benchmark with several
// methods create them) and alive side by side, switched with make_current().
#include "gl/gl_test_support.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gl_readback.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace oqbench {
namespace {

// The backends this machine offers (osmesa always; EGL where it works).
std::vector<std::string> working_backends() {
  std::vector<std::string> backends = {"osmesa"};
  for (const char* b : {"egl", "egl-device"})
    if (test::try_context(b)) backends.push_back(b);
  return backends;
}

// Creates a texture in the current context, fills it with `value` and reads it back.
float fill_and_read(float value) {
  GlTexture2D texture(3, 2, TextureFormat::R32F);
  texture.clear(&value);
  const std::vector<float> back = read_texture<float>(texture);
  gl_check("fill_and_read");
  return back.at(5);
}

TEST(GlContexts, ManyOneAfterAnother) {
  const std::vector<std::string> backends = working_backends();
  for (int i = 0; i < 12; ++i) {
    const std::string& backend = backends[std::size_t(i) % backends.size()];
    GlContext context(backend);
    EXPECT_TRUE(context.is_current());
    EXPECT_EQ(context.info().backend, backend);
    EXPECT_EQ(fill_and_read(float(i) + 0.5f), float(i) + 0.5f) << backend << " #" << i;
  }
}

TEST(GlContexts, SideBySideWithMakeCurrent) {
  const std::vector<std::string> backends = working_backends();
  const std::string other = backends.size() > 1 ? backends[1] : "osmesa";
  auto first = std::make_unique<GlContext>("osmesa");
  auto first_texture = std::make_unique<GlTexture2D>(3, 2, TextureFormat::R32F);
  const float one = 1.0f;
  first_texture->clear(&one);

  auto second = std::make_unique<GlContext>(other);  // now current
  EXPECT_TRUE(second->is_current());
  EXPECT_FALSE(first->is_current());
  EXPECT_EQ(fill_and_read(2.0f), 2.0f);

  first->make_current();
  EXPECT_TRUE(first->is_current());
  EXPECT_EQ(read_texture<float>(*first_texture).at(0), 1.0f) << "first context's texture kept";
  EXPECT_EQ(fill_and_read(3.0f), 3.0f);

  second->make_current();
  EXPECT_EQ(fill_and_read(4.0f), 4.0f);

  first->make_current();
  first_texture.reset();  // GL objects go while their context is current
  first.reset();
  second->make_current();
  EXPECT_EQ(fill_and_read(5.0f), 5.0f);
  std::printf("[gl] contexts side by side: osmesa + %s\n", other.c_str());
}

}  // namespace
}  // namespace oqbench
