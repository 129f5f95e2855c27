// The ray tree of a frame: which sets it holds, in which order and layout, and that its bounce 0
// reproduces the harness's direct shading exactly.
#include "reference/reference_casters.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace oqbench {
namespace {

struct Room {
  Scene scene;
  PinholeCamera camera{default_room_camera(), 96, 72};
  std::unique_ptr<RayCaster> caster;
  Room() {
    DefaultRoomParams p;
    p.object_triangles = 2000;
    scene = make_default_room(p);
    caster = make_reference_caster("embree-packet16");
    caster->build(scene);
  }
  WhittedTracer tracer(const WhittedParams& params) const {
    return WhittedTracer(scene, optical_properties(scene), default_room_light(), params);
  }
};

TEST(WhittedTree, SetsInCastingOrder) {
  Room room;
  const WhittedTracer tracer = room.tracer(WhittedParams{});
  const RayTree tree = trace_ray_tree(*room.caster, tracer, room.camera);
  ASSERT_EQ(tree.sets.size(), 11u);
  EXPECT_EQ(tree.sets[0].type, RayType::primary);
  EXPECT_TRUE(tree.sets[0].camera);
  // Per hit level k = 0..3: its shadow rays (bounce k), then for k < max_depth the reflection and
  // refraction rays that start there (bounce k).
  for (int k = 0; k <= 3; ++k) {
    const std::size_t shadow = 1 + 3 * std::size_t(k);
    EXPECT_EQ(tree.sets[shadow].type, RayType::shadow);
    EXPECT_EQ(tree.sets[shadow].bounce, k);
    if (k < 3) {
      EXPECT_EQ(tree.sets[shadow + 1].type, RayType::reflection);
      EXPECT_EQ(tree.sets[shadow + 2].type, RayType::refraction);
      EXPECT_EQ(tree.sets[shadow + 1].bounce, k);
      EXPECT_EQ(tree.sets[shadow + 2].bounce, k);
      EXPECT_EQ(tree.sets[shadow + 1].hit_level(), k + 1);
    }
    if (k == 0) {
      EXPECT_EQ(tree.sets[0].shadow_set, 1);
      continue;
    }
    // The shadow set stacks the shadow rays of both closest-hit sets whose hits are at level k.
    const std::size_t refl = shadow - 2, refr = shadow - 1;
    EXPECT_EQ(tree.sets[shadow].layers, tree.sets[refl].layers + tree.sets[refr].layers);
    EXPECT_EQ(tree.sets[refl].shadow_set, int(shadow));
    EXPECT_EQ(tree.sets[refl].shadow_offset, 0u);
    EXPECT_EQ(tree.sets[refr].shadow_offset, tree.sets[refl].rays.rays.size());
  }
  EXPECT_EQ(*tree.find(RayType::refraction, 1), 6u);
  EXPECT_FALSE(tree.find(RayType::reflection, 3).has_value());
  EXPECT_EQ(tree.max_bounce(), 3);
  for (const RayTreeSet& s : tree.sets) {
    EXPECT_EQ(s.rays.width, 96);
    EXPECT_EQ(s.rays.height, 72 * s.layers);
    EXPECT_GE(s.layers, 1);
    EXPECT_EQ(s.active, s.rays.active_count());
    if (s.occlusion()) continue;
    ASSERT_EQ(s.weight.size(), s.rays.rays.size());
    for (std::size_t i = 0; i < s.weight.size(); ++i) {
      const float w = std::max({s.weight[i].x, s.weight[i].y, s.weight[i].z});
      if (s.rays.rays[i].active()) {
        EXPECT_GE(w, tracer.params().min_throughput);
        EXPECT_LE(w, 1.f);
      } else {
        EXPECT_EQ(w, 0.f);
      }
    }
  }
  // The room's mirror and glass sphere are in view: every bounce has reflection and refraction
  // rays, and glass makes a second layer (reflection of the inside ray, besides the mirror's).
  for (int b = 0; b <= 2; ++b) {
    EXPECT_GT(tree.sets[*tree.find(RayType::reflection, b)].active, 100u) << b;
    EXPECT_GT(tree.sets[*tree.find(RayType::refraction, b)].active, 100u) << b;
  }
  EXPECT_GE(tree.sets[*tree.find(RayType::reflection, 1)].layers, 2);
}

TEST(WhittedTree, BounceZeroIsTheHarnessDirectShading) {
  Room room;
  WhittedParams p;
  p.max_depth = 0;
  const WhittedTracer tracer = room.tracer(p);
  RayTreeResults res;
  const RayTree tree = trace_ray_tree(*room.caster, tracer, room.camera, &res);
  ASSERT_EQ(tree.sets.size(), 2u);
  // The same shadow rays as make_shadow_rays (every room material takes direct light).
  const RayImage shadow = make_shadow_rays(room.scene, res.hits[0], 96, 72, room.camera.origin(), default_room_light());
  ASSERT_EQ(tree.sets[1].rays.rays.size(), shadow.rays.size());
  for (std::size_t i = 0; i < shadow.rays.size(); ++i) {
    const Ray& a = tree.sets[1].rays.rays[i];
    const Ray& b = shadow.rays[i];
    ASSERT_EQ(a.active(), b.active()) << i;
    if (!a.active()) continue;
    EXPECT_EQ(a.org, b.org);
    EXPECT_EQ(a.dir, b.dir);
    EXPECT_EQ(a.tfar, b.tfar);
  }
  const RgbImage direct =
      shade_direct(room.scene, room.camera, default_room_light(), res.hits[0], &shadow, res.occluded[1]);
  const RgbImage whitted = tracer.composite(tree, res);
  for (std::size_t i = 0; i < direct.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(whitted.pixels[i][k], direct.pixels[i][k], 1e-6f) << i;
}

TEST(WhittedTree, DepthAndRayTypesAsAsked) {
  Room room;
  WhittedParams p;
  p.max_depth = 1;
  p.refraction = false;
  p.shadows = false;
  const RayTree tree = trace_ray_tree(*room.caster, room.tracer(p), room.camera);
  ASSERT_EQ(tree.sets.size(), 2u);
  EXPECT_EQ(tree.sets[0].type, RayType::primary);
  EXPECT_EQ(tree.sets[1].type, RayType::reflection);
  EXPECT_EQ(tree.sets[1].bounce, 0);
  EXPECT_EQ(tree.sets[0].shadow_set, -1);
  // Fewer rays when weak ones are cut off earlier.
  WhittedParams all;
  WhittedParams strict = all;
  strict.min_throughput = 0.2f;
  const RayTree full = trace_ray_tree(*room.caster, room.tracer(all), room.camera);
  const RayTree cut = trace_ray_tree(*room.caster, room.tracer(strict), room.camera);
  std::size_t n_full = 0, n_cut = 0;
  for (const RayTreeSet& s : full.sets) n_full += s.type == RayType::primary || s.occlusion() ? 0 : s.active;
  for (const RayTreeSet& s : cut.sets) n_cut += s.type == RayType::primary || s.occlusion() ? 0 : s.active;
  EXPECT_LT(n_cut, n_full);
  EXPECT_GT(n_cut, 0u);
}

TEST(WhittedTree, NoSecondaryRayHitsItsOwnSurface) {
  Room room;
  const WhittedTracer tracer = room.tracer(WhittedParams{});
  RayTreeResults res;
  const RayTree tree = trace_ray_tree(*room.caster, tracer, room.camera, &res);
  const float min_t = 1e-4f * room.scene.bounds().diagonal();
  for (std::size_t s = 0; s < tree.sets.size(); ++s) {
    if (tree.sets[s].type == RayType::primary || tree.sets[s].occlusion()) continue;
    std::size_t near = 0;
    for (std::size_t i = 0; i < res.hits[s].size(); ++i)
      near += tree.sets[s].rays.rays[i].active() && res.hits[s][i].hit() && res.hits[s][i].t < min_t;
    EXPECT_EQ(near, 0u) << ray_type_name(tree.sets[s].type) << " bounce " << tree.sets[s].bounce;
  }
}

TEST(WhittedTree, SharedRaysGiveEveryMethodTheSameWork) {
  Room room;
  const WhittedTracer tracer = room.tracer(WhittedParams{});
  RayTreeResults setup;
  const RayTree tree = trace_ray_tree(*room.caster, tracer, room.camera, &setup);
  auto single = make_reference_caster("embree-single");
  single->build(room.scene);
  std::vector<FrameStats> stats;
  const RayTreeResults r = trace_tree(*single, room.camera, tree, &stats);
  EXPECT_EQ(stats.size(), tree.sets.size());
  for (std::size_t i = 0; i < tree.sets.size(); ++i) {
    EXPECT_EQ(set_agreement(tree, i, r, setup), 1.0) << i;
    EXPECT_EQ(set_hits(tree, i, r), set_hits(tree, i, setup)) << i;
  }
  // The mirror and the glass show up in the image: it differs from direct shading.
  const RgbImage whitted = tracer.composite(tree, r);
  const RgbImage direct =
      shade_direct(room.scene, room.camera, default_room_light(), r.hits[0], &tree.sets[1].rays, r.occluded[1]);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < direct.pixels.size(); ++i)
    differ += glm::length(whitted.pixels[i] - direct.pixels[i]) > 0.02f;
  EXPECT_GT(differ, direct.pixels.size() / 50);
}

TEST(WhittedTree, IncompleteResultsAreRejected) {
  Room room;
  const WhittedTracer tracer = room.tracer(WhittedParams{});
  const RayTree tree = trace_ray_tree(*room.caster, tracer, room.camera);
  RayTreeResults partial;
  partial.resize_for(tree);
  EXPECT_THROW(tracer.composite(tree, partial), std::invalid_argument);
}

}  // namespace
}  // namespace oqbench
