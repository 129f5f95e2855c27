#include "renderer/oq/cast_time.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

const std::map<std::string, double> kFramePasses = {
    {"gbuffer", 1.0},     {"shading", 2.0},         {"ray_init", 4.0},     {"upload", 8.0},
    {"merge", 16.0},      {"render_visible", 32.0}, {"query", 64.0},       {"render_new", 128.0},
    {"composite", 256.0}, {"readback", 512.0},      {"query_wait", 1024.0}};

TEST(CastTime, ACastOfRaysCountsTheFourPairingSteps) {
  EXPECT_EQ(cast_ms(kFramePasses, CastRow::Rays), 16.0 + 32.0 + 64.0 + 128.0);
  EXPECT_EQ(cast_ms({{"upload", 3.0}, {"readback", 5.0}, {"query_wait", 7.0}}, CastRow::Rays), 0.0);
  EXPECT_EQ(cast_ms({}, CastRow::Rays), 0.0);
}

TEST(CastTime, AFrameCountsEveryPassButTheReadback) {
  EXPECT_EQ(cast_ms(kFramePasses, CastRow::Frame), 511.0);  // query_wait is part of query
  EXPECT_EQ(cast_ms({{"readback", 5.0}, {"query_wait", 7.0}}, CastRow::Frame), 0.0);
}

// The sums are those the two places computed before the rule had one definition: the four steps
// left to right, the frame's passes in name order.
TEST(CastTime, SumsInTheOrderOfTheOldRules) {
  const std::map<std::string, double> p = {{"merge", 0.1},        {"render_visible", 0.2}, {"query", 0.3},
                                           {"render_new", 1e-17}, {"upload", 0.7},         {"readback", 9.0}};
  EXPECT_EQ(cast_ms(p, CastRow::Rays), 0.1 + 0.2 + 0.3 + 1e-17);
  double frame = 0.0;
  for (const auto& [pass, ms] : p)
    if (pass != "readback") frame += ms;
  EXPECT_EQ(cast_ms(p, CastRow::Frame), frame);
}

}  // namespace
}  // namespace oqbench::oq
