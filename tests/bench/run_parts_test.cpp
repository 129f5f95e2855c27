// The run's small parts: the image names (bench/run/image_files.hpp) and the totals by method,
// ray type and bounce (bench/run/run_totals.hpp).
#include "bench/run/image_files.hpp"
#include "bench/run/run_totals.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace oqbench {
namespace {

TEST(ImageFiles, EveryNameTheRunWrites) {
  EXPECT_EQ(image_stem("room", "oq", ImageKind::whitted, 0), "room-oq-f0000");
  EXPECT_EQ(image_stem("room", "oq", ImageKind::vs_groundtruth, 12), "room-oq-vs-groundtruth-f0012");
  EXPECT_EQ(image_stem("room", "truth", ImageKind::errors, 3), "room-truth-errors-f0003");
  EXPECT_EQ(image_stem("room", "oq", ImageKind::frame, 49), "room-oq-frame-f0049");
  EXPECT_EQ(image_stem("room", "oq", ImageKind::frame_vs_groundtruth_direct, 1),
            "room-oq-frame-vs-groundtruth-direct-f0001");
  EXPECT_EQ(image_stem("room", kGroundTruthImages, ImageKind::whitted, 0), "room-groundtruth-f0000");
  EXPECT_EQ(image_stem("room", kGroundTruthImages, ImageKind::direct, 0), "room-groundtruth-direct-f0000");
  EXPECT_EQ(image_stem("room", kReferenceImages, ImageKind::whitted, 10000), "room-reference-f10000");
  EXPECT_EQ(image_stem("room", kReferenceImages, ImageKind::direct, 7), "room-reference-direct-f0007");
}

FrameRow row(const std::string& method, const std::string& type, int bounce, std::uint64_t rays, double ms,
             std::optional<double> hit, std::optional<double> shadow) {
  FrameRow r;
  r.method = method;
  r.ray_type = type;
  r.bounce = bounce;
  r.rays = rays;
  r.cast_ms = ms;
  r.hit_agreement = hit;
  r.shadow_agreement = shadow;
  return r;
}

TEST(RunTotals, SumsByMethodRayTypeAndBounce) {
  RunTotals totals;
  totals.add(row("oq", "shadow", 1, 10, 2.0, 0.5, 0.9));  // a shadow row's agreement is shadow_agreement
  totals.add(row("oq", "shadow", 1, 30, 1.0, std::nullopt, 0.8));
  totals.add(row("oq", "primary", 0, 100, 4.0, 1.0, std::nullopt));
  totals.add(row("embree-single", "frame", 0, 5, 1.0, std::nullopt, std::nullopt));
  KeptRow kept;
  kept.method = "oq";
  kept.ray_type = "primary";
  kept.rays = 100;
  kept.cast_ms = 6.0;
  kept.agreement = 0.75;
  totals.add(kept);

  std::vector<TotalsKey> keys;
  for (const auto& [key, t] : totals.by_key()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<TotalsKey>{{"embree-single", "frame", 0}, {"oq", "primary", 0}, {"oq", "shadow", 1}}));
  const Totals& shadow = totals.by_key().at({"oq", "shadow", 1});
  EXPECT_EQ(shadow.rays, 40u);
  EXPECT_EQ(shadow.cast_ms, 3.0);
  EXPECT_EQ(shadow.frames, 2);
  EXPECT_TRUE(shadow.validated);
  EXPECT_EQ(shadow.min_agreement, 0.8);
  const Totals& primary = totals.by_key().at({"oq", "primary", 0});
  EXPECT_EQ(primary.frames, 2);
  EXPECT_EQ(primary.min_agreement, 0.75);
  EXPECT_FALSE(totals.by_key().at({"embree-single", "frame", 0}).validated);
}

TEST(RunTotals, BouncesInNumericOrder) {
  RunTotals totals;
  for (int b : {2, 0, 1}) totals.add(row("truth", "reflection", b, 1, 1.0, 1.0, std::nullopt));
  std::vector<int> bounces;
  for (const auto& [key, t] : totals.by_key()) bounces.push_back(key.bounce);
  EXPECT_EQ(bounces, (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace oqbench
