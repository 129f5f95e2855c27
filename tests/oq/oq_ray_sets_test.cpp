// Ray sets of the OQ method (the RaySet each cast names): one QPH per ray type and bounce level,
// kept across frames and independent of each other, ping-pong ray textures between bounces, and
// only live rays take part (patches without a castable ray are never queried nor rendered).
#include "oq_test_support.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "secondary_ray_builders.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>

namespace oqbench::oq {
namespace {

using test::closest;
using test::occluded;

PinholeCamera room_camera(int w, int h) {
  CameraPose pose;
  pose.position = {0.3f, 0.2f, 1.5f};
  pose.forward = glm::vec3(-0.1f, -0.15f, -1.f);
  pose.fov_y_deg = 70.f;
  return PinholeCamera(pose, w, h);
}

// The rays of a two-bounce frame in the box room, from the ground truth's hits.
struct RoomRays {
  RayImage reflection0, reflection1, reflection2, refraction0, shadow0, shadow1;
};

RoomRays room_rays(const Scene& scene, RayCaster& truth, const PinholeCamera& cam) {
  const glm::vec3 light(0.6f, 1.5f, 0.4f);
  RoomRays r;
  const RayImage primary = test::camera_rays(cam);
  const std::vector<Hit> h0 = test::primary_hits(truth, cam);
  r.reflection0 = test::reflected(scene, primary, h0);
  const std::vector<Hit> h1 = closest(truth, r.reflection0);
  r.reflection1 = test::reflected(scene, r.reflection0, h1);
  r.reflection2 = test::reflected(scene, r.reflection1, closest(truth, r.reflection1));
  r.refraction0 = test::scattered(scene, primary, h0, 5);
  r.shadow0 = test::shadow_rays_at(scene, primary, h0, light);
  r.shadow1 = test::shadow_rays_at(scene, r.reflection0, h1, light);
  return r;
}

struct SetRun {
  RayType type;
  int bounce;
  const RayImage* rays;
  bool occlusion;
};

// Casts every set once per frame with `oq` (in the given order), checks each against truth and
// returns the queries per set and frame.
std::map<std::pair<RayType, int>, std::vector<std::uint64_t>> run_sets(OqMethod& oq, RayCaster& truth,
                                                                       const std::vector<SetRun>& sets, int frames) {
  std::map<std::pair<RayType, int>, std::vector<std::uint64_t>> queries;
  for (int f = 0; f < frames; ++f)
    for (const SetRun& s : sets) {
      SCOPED_TRACE(testing::Message() << ray_type_name(s.type) << " " << s.bounce << " frame " << f);
      FrameStats st;
      if (s.occlusion) {
        std::vector<std::uint8_t> got(s.rays->rays.size());
        oq.trace_occluded(RaySet{s.type, s.bounce}, *s.rays, got, st);
        EXPECT_GE(shadow_agreement(*s.rays, got, occluded(truth, *s.rays)), 0.9995);  // measured: 1.0
      } else {
        std::vector<Hit> got(s.rays->rays.size());
        oq.trace_closest(RaySet{s.type, s.bounce}, *s.rays, got, st);
        EXPECT_GE(test::active_hit_agreement(*s.rays, got, closest(truth, *s.rays)), 0.9995);  // measured: 1.0
      }
      queries[{s.type, s.bounce}].push_back(st.counters.at("queries"));
    }
  return queries;
}

TEST(OqRaySets, OneQphPerTypeAndBounceKeptAcrossFramesAndIndependent) {
  const Scene scene = make_box_room(4.f);
  auto truth = test::truth_for(scene);
  const PinholeCamera cam = room_camera(64, 48);
  const RoomRays rays = room_rays(scene, *truth, cam);
  ASSERT_GT(rays.reflection1.active_count(), rays.reflection1.rays.size() / 2);
  const std::vector<SetRun> sets = {{RayType::reflection, 0, &rays.reflection0, false},
                                    {RayType::refraction, 0, &rays.refraction0, false},
                                    {RayType::reflection, 1, &rays.reflection1, false},
                                    {RayType::shadow, 0, &rays.shadow0, true},
                                    {RayType::shadow, 1, &rays.shadow1, true}};
  OqParams p = test::small_params();
  p.sph_depth = 4;
  OqMethod oq(p);
  oq.build(scene);
  const auto queries = run_sets(oq, *truth, sets, 3);

  ASSERT_EQ(oq.ray_sets().size(), sets.size());
  for (const RaySetInfo& info : oq.ray_sets()) {
    EXPECT_EQ(info.frames, 3) << ray_set_name(info.key) << " " << info.key.bounce;
    EXPECT_EQ(info.key.any_hit, info.key.type == RayType::shadow);
  }
  for (const auto& [key, q] : queries) {
    SCOPED_TRACE(testing::Message() << ray_type_name(key.first) << " " << key.second << ": " << q[0] << " " << q[1]
                                    << " " << q[2]);
    ASSERT_GT(q[0], 20u);
    EXPECT_LT(double(q[1]), 0.6 * double(q[0]));
    EXPECT_LT(double(q[2]), 0.6 * double(q[0]));
  }
  // Each set's QPH is its own: cast alone, a set issues exactly the queries it issued between the
  // others (the same deterministic pairing on the same rays).
  OqMethod alone(p);
  alone.build(scene);
  const auto q1 = run_sets(alone, *truth, {sets[2]}, 3);
  EXPECT_EQ(q1.at({RayType::reflection, 1}), queries.at({RayType::reflection, 1}));

  // reset_pairing() forgets every set: each issues its first frame's queries again.
  oq.reset_pairing();
  const auto again = run_sets(oq, *truth, sets, 1);
  for (const auto& [key, q] : again)
    EXPECT_EQ(q[0], queries.at(key)[0]) << ray_type_name(key.first) << " " << key.second;

  // Coherence off: every set starts from the roots before each use.
  p.temporal_coherence = false;
  OqMethod off(p);
  off.build(scene);
  for (const auto& [key, q] : run_sets(off, *truth, sets, 2)) {
    EXPECT_EQ(q[0], queries.at(key)[0]) << ray_type_name(key.first) << " " << key.second;
    EXPECT_EQ(q[1], q[0]) << ray_type_name(key.first) << " " << key.second;
  }
}

TEST(OqRaySets, EachCastNamesItsSetAndBadSetsThrow) {
  const Scene scene = make_grid_scene(4);
  OqMethod oq(test::small_params());
  oq.build(scene);
  RayImage rays(16, 8);
  Ray r;
  r.org = {0.f, 1.f, 0.f};
  r.dir = {0.f, -1.f, 0.f};
  rays.rays[3] = r;
  std::vector<Hit> hits(rays.rays.size());
  std::vector<std::uint8_t> occ(rays.rays.size());
  FrameStats s;
  oq.trace_closest(RaySet{RayType::refraction, 0}, rays, hits, s);
  oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, occ, s);
  EXPECT_TRUE(hits[3].hit());
  EXPECT_EQ(occ[3], 1);
  auto names = [&] {
    std::vector<std::string> out;
    for (const RaySetInfo& i : oq.ray_sets())
      out.push_back(ray_set_name(i.key) + "/" + std::to_string(i.key.bounce) + (i.key.any_hit ? "/any" : ""));
    return out;
  };
  EXPECT_EQ(names(), (std::vector<std::string>{"shadow/0/any", "refraction/0"}));  // by RayType
  // The same set cast twice is one set; trace_closest and trace_occluded of one RaySet are
  // separate sets (closest and any hit).
  oq.trace_closest(RaySet{RayType::reflection, 2}, rays, hits, s);
  oq.trace_closest(RaySet{RayType::reflection, 2}, rays, hits, s);
  oq.trace_occluded(RaySet{RayType::reflection, 2}, rays, occ, s);
  EXPECT_EQ(names(), (std::vector<std::string>{"shadow/0/any", "reflection/2", "reflection/2/any", "refraction/0"}));
  EXPECT_EQ(oq.ray_sets()[1].frames, 2);
  EXPECT_THROW(oq.trace_closest(RaySet{RayType::reflection, -1}, rays, hits, s), std::invalid_argument);
  EXPECT_THROW(oq.trace_occluded(RaySet{RayType::shadow, -1}, rays, occ, s), std::invalid_argument);
}

TEST(OqRaySets, PingPongTexturesPerTypeAndBounceParity) {
  const Scene scene = make_box_room(4.f);
  auto truth = test::truth_for(scene);
  const PinholeCamera cam = room_camera(32, 24);
  const RoomRays rays = room_rays(scene, *truth, cam);
  OqMethod oq(test::small_params());
  oq.build(scene);
  // Bounce 2 in between: it shares bounce 0's pair, so bounce 1's must survive both uploads.
  const std::vector<SetRun> sets = {{RayType::reflection, 0, &rays.reflection0, false},
                                    {RayType::reflection, 1, &rays.reflection1, false},
                                    {RayType::reflection, 2, &rays.reflection2, false},
                                    {RayType::refraction, 0, &rays.refraction0, false}};
  run_sets(oq, *truth, sets, 2);
  std::map<std::pair<std::string, int>, unsigned> tex;
  for (const RaySetInfo& i : oq.ray_sets()) tex[{ray_set_name(i.key), i.key.bounce}] = i.ray_origin_texture;
  EXPECT_NE(tex.at({"reflection", 0}), 0u);
  EXPECT_NE(tex.at({"reflection", 0}), tex.at({"reflection", 1}));
  EXPECT_EQ(tex.at({"reflection", 0}), tex.at({"reflection", 2}));
  EXPECT_NE(tex.at({"reflection", 0}), tex.at({"refraction", 0}));

  // A set whose image grows (a bounce with two layers of rays stacked) gets a QPH over the new
  // size; the pair grows to fit, the other sets keep theirs.
  RayImage layered(32, 48);
  for (std::size_t i = 0; i < rays.reflection1.rays.size(); ++i) {
    layered.rays[i] = rays.reflection1.rays[i];
    layered.rays[i + rays.reflection1.rays.size()] = rays.refraction0.rays[i];
  }
  std::vector<Hit> got(layered.rays.size());
  FrameStats s;
  oq.trace_closest(RaySet{RayType::reflection, 1}, layered, got, s);
  EXPECT_GE(test::active_hit_agreement(layered, got, closest(*truth, layered)), 0.9995);  // measured: 1.0
  for (const RaySetInfo& i : oq.ray_sets()) {
    const bool grown = i.key.type == RayType::reflection && i.key.bounce == 1;
    EXPECT_EQ(i.height, grown ? 48 : 24);
    EXPECT_EQ(i.frames, grown ? 1 : 2);
  }
  // Sets of different sizes, interleaved over frames (the pair programs are shared by all sets:
  // each set's size and depth scale must be its own in every pass). Bounce 3 shares bounce 1's
  // pair, now larger than its image: it reads only the texels it needs.
  run_sets(oq, *truth,
           {{RayType::reflection, 0, &rays.reflection0, false},
            {RayType::reflection, 1, &layered, false},
            {RayType::reflection, 3, &rays.reflection2, false},
            {RayType::refraction, 0, &rays.refraction0, false},
            {RayType::shadow, 0, &rays.shadow0, true},
            {RayType::shadow, 1, &layered, true}},
           2);
}

TEST(OqRaySets, OnlyLiveRaysTakePart) {
  const Scene scene = make_grid_scene(8);
  auto truth = test::truth_for(scene);
  CameraPose pose;
  pose.position = {0.3f, 1.2f, 2.2f};
  pose.forward = glm::vec3(0.f) - pose.position;
  pose.fov_y_deg = 55.f;
  const PinholeCamera cam(pose, 64, 48);
  const RayImage full = test::shadow_rays_at(scene, test::camera_rays(cam), test::primary_hits(*truth, cam),
                                             glm::vec3(1.5f, 0.45f, 1.2f));
  RayImage sparse(full.width, full.height), left(full.width, full.height);
  std::size_t kept = 0, seen = 0;
  for (std::size_t i = 0; i < full.rays.size(); ++i) {
    if (!full.rays[i].active()) continue;
    if (seen++ % 151 == 0) {  // a handful of rays spread over the image
      sparse.rays[i] = full.rays[i];
      ++kept;
    }
    if (int(i % std::size_t(full.width)) < full.width / 2) left.rays[i] = full.rays[i];
  }
  ASSERT_GE(kept, 4u);
  auto first_frame = [&](const RayImage& rays) {
    OqMethod oq(test::small_params());
    oq.build(scene);
    std::vector<std::uint8_t> got(rays.rays.size());
    FrameStats s;
    oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, got, s);
    EXPECT_GE(shadow_agreement(rays, got, occluded(*truth, rays)), 0.9995);  // measured: 1.0
    return std::make_pair(s, oq.ray_sets().at(0));
  };
  const auto [sf, info_full] = first_frame(full);
  const auto [ss, info_sparse] = first_frame(sparse);
  const auto [sl, info_left] = first_frame(left);
  const auto [sn, info_none] = first_frame(RayImage(full.width, full.height));
  EXPECT_LT(double(ss.counters.at("queries")), 0.25 * double(sf.counters.at("queries")))
      << ss.counters.at("queries") << " vs " << sf.counters.at("queries");
  EXPECT_LT(sl.counters.at("queries"), sf.counters.at("queries"));
  EXPECT_LT(info_sparse.live_patches, info_left.live_patches);
  EXPECT_LT(info_left.live_patches, info_full.live_patches);
  EXPECT_GT(info_sparse.last.pairs_skipped, 0u);
  // Not one live ray: nothing is queried or rendered.
  EXPECT_EQ(sn.counters.at("queries"), 0u);
  EXPECT_EQ(sn.counters.at("pairs_rendered"), 0u);
  EXPECT_EQ(sn.counters.at("box_tests"), 0u);
  EXPECT_EQ(info_none.live_patches, 0u);
  EXPECT_EQ(info_none.last.pairs_skipped, 1u);  // the root pair
}

}  // namespace
}  // namespace oqbench::oq
