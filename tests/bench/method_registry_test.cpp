// Every registered method builds from a config, and only the OQ method renders whole frames
// itself (the capability the frame loop asks for instead of casting to a concrete type).
#include "bench/method_registry.hpp"
#include "bench/config.hpp"
#include "renderer/core/frame_renderer.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

TEST(MethodRegistry, OnlyTheOqMethodRendersFrames) {
  const BenchConfig config = default_config({});
  ASSERT_FALSE(method_names().empty());
  for (const std::string& name : method_names()) {
    const auto m = make_method(name, config);
    ASSERT_TRUE(m) << name;
    EXPECT_EQ(m->name(), name);
    EXPECT_EQ(m->frame_renderer() != nullptr, name == "oq") << name;
  }
}

}  // namespace
}  // namespace oqbench
