// "Model only what the scene needs": the ray types a run casts and why the others are not cast.
#include "renderer/plan/ray_plan.hpp"
#include "bench/ray_plan_table.hpp"
#include "bench/whitted_config.hpp"

#include "reference/reference_casters.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <gtest/gtest.h>

namespace oqbench {
namespace {

const std::vector<RayType> kAll(kAllRayTypes.begin(), kAllRayTypes.end());
const glm::vec3 kLight(0.f, 2.f, 0.f);

Scene room() {
  DefaultRoomParams p;
  p.object_triangles = 500;
  return make_default_room(p);
}

template <class T>
bool has(const std::vector<T>& v, const T& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(RayPlan, DefaultRoomNeedsEverything) {
  const Scene s = room();
  const RayPlan plan = make_ray_plan(s, optical_properties(s), kLight, kAll, false, 3, SampleCounts{4, 2});
  for (RayType t : kAllRayTypes) {
    EXPECT_TRUE(plan.runs(t)) << ray_type_name(t);
    EXPECT_TRUE(plan.at(t).reason.empty()) << plan.at(t).reason;
  }
  EXPECT_EQ(plan.at(RayType::ao).samples, 4);
  EXPECT_EQ(plan.at(RayType::diffuse).samples, 2);
  EXPECT_EQ(plan.at(RayType::ao).last_bounce, 0);
  EXPECT_EQ(plan.at(RayType::primary).samples, 0);
  // Bounces as RaySet counts them: from the hits at level 0 (primary) on.
  EXPECT_EQ(plan.at(RayType::reflection).first_bounce, 0);
  EXPECT_EQ(plan.at(RayType::reflection).last_bounce, 2);
  EXPECT_EQ(plan.at(RayType::shadow).first_bounce, 0);
  EXPECT_EQ(plan.at(RayType::shadow).last_bounce, 3);
  EXPECT_TRUE(has(plan.at(RayType::reflection).sources, std::string("mirror")));
  EXPECT_TRUE(has(plan.at(RayType::reflection).sources, std::string("glass")));
  EXPECT_EQ(plan.at(RayType::refraction).sources, std::vector<std::string>{"glass"});
  using C = GBufferChannel;
  for (C c : {C::depth, C::normal, C::diffuse, C::mirror, C::transparency, C::ior})
    EXPECT_TRUE(has(plan.gbuffer_channels, c)) << gbuffer_channel_name(c);
  for (RenderPass p : {RenderPass::gbuffer, RenderPass::shading, RenderPass::ray_init, RenderPass::composite})
    EXPECT_TRUE(has(plan.passes, p)) << render_pass_name(p);
  EXPECT_TRUE(plan.warnings.empty());
}

TEST(RayPlan, NoGlassNoRefractionNoMirrorNoReflection) {
  const Scene grid = make_grid_scene(4);  // diffuse only
  const RayPlan plan = make_ray_plan(grid, optical_properties(grid), kLight, kAll, false, 3);
  EXPECT_TRUE(plan.runs(RayType::primary));
  EXPECT_TRUE(plan.runs(RayType::shadow));
  EXPECT_FALSE(plan.runs(RayType::reflection));
  EXPECT_FALSE(plan.runs(RayType::refraction));
  EXPECT_NE(plan.at(RayType::reflection).reason.find("no material with mirror weight"), std::string::npos);
  EXPECT_NE(plan.at(RayType::refraction).reason.find("no transparent material"), std::string::npos);
  EXPECT_FALSE(has(plan.gbuffer_channels, GBufferChannel::transparency));
  EXPECT_FALSE(has(plan.gbuffer_channels, GBufferChannel::mirror));
  EXPECT_FALSE(has(plan.passes, RenderPass::composite));
  EXPECT_TRUE(has(plan.passes, RenderPass::ray_init));  // shadow rays
  EXPECT_TRUE(plan.warnings.empty()) << "the default list is no explicit request";

  // A mirror but no glass: reflection only.
  Scene mirror = make_grid_scene(4);
  mirror.materials[0].illum = 3;
  mirror.materials[0].ks = glm::vec3(0.8f);
  const RayPlan m = make_ray_plan(mirror, optical_properties(mirror), kLight, kAll, false, 3);
  EXPECT_TRUE(m.runs(RayType::reflection));
  EXPECT_FALSE(m.runs(RayType::refraction));
  EXPECT_TRUE(has(m.gbuffer_channels, GBufferChannel::mirror));
  EXPECT_FALSE(has(m.gbuffer_channels, GBufferChannel::ior));
}

TEST(RayPlan, ExplicitRequestsTheSceneCannotServeAreWarnedAbout) {
  const Scene grid = make_grid_scene(2);
  const RayPlan plan = make_ray_plan(grid, optical_properties(grid), kLight,
                                     std::vector<RayType>{RayType::primary, RayType::refraction}, true, 3);
  ASSERT_EQ(plan.warnings.size(), 1u);
  EXPECT_NE(plan.warnings[0].find("'refraction'"), std::string::npos) << plan.warnings[0];
  EXPECT_NE(plan.warnings[0].find("0 rays"), std::string::npos) << plan.warnings[0];
  EXPECT_TRUE(plan.zero_rows(RayType::refraction));
  EXPECT_FALSE(plan.zero_rows(RayType::reflection));  // not asked for: no rows at all
  EXPECT_FALSE(plan.at(RayType::shadow).run);
  EXPECT_NE(plan.at(RayType::shadow).reason.find("not in run.ray_types"), std::string::npos);
}

TEST(RayPlan, LightDepthAndUnusedMaterials) {
  const Scene s = room();
  const RayPlan dark = make_ray_plan(s, optical_properties(s), std::nullopt, kAll, true, 3, SampleCounts{1, 1});
  EXPECT_FALSE(dark.runs(RayType::shadow));
  EXPECT_NE(dark.at(RayType::shadow).reason.find("no point light"), std::string::npos);
  EXPECT_EQ(dark.warnings.size(), 1u);
  EXPECT_TRUE(dark.runs(RayType::ao));  // AO and diffuse rays need no light

  // A sample count of 0 casts none: asked for, they are zero rows, with the reason.
  const RayPlan none = make_ray_plan(s, optical_properties(s), kLight, kAll, true, 3, SampleCounts{0, 3});
  EXPECT_TRUE(none.zero_rows(RayType::ao));
  EXPECT_EQ(none.at(RayType::ao).reason, "render.ao_samples = 0");
  EXPECT_EQ(none.at(RayType::ao).samples, 0);
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_NE(none.warnings[0].find("'ao'"), std::string::npos) << none.warnings[0];
  EXPECT_TRUE(none.runs(RayType::diffuse));

  const RayPlan flat = make_ray_plan(s, optical_properties(s), kLight, kAll, false, 0);
  EXPECT_FALSE(flat.runs(RayType::reflection));
  EXPECT_FALSE(flat.runs(RayType::refraction));
  EXPECT_EQ(flat.at(RayType::refraction).reason, "render.max_depth = 0");

  // A glass material that no triangle uses does not count.
  Scene grid = make_grid_scene(2);
  Material glass;
  glass.name = "unused-glass";
  glass.illum = 7;
  glass.ni = 1.5f;
  grid.materials.push_back(glass);
  const RayPlan p = make_ray_plan(grid, optical_properties(grid), kLight, kAll, false, 3);
  EXPECT_FALSE(p.runs(RayType::refraction));
}

TEST(RayPlan, Table) {
  const Scene grid = make_grid_scene(2);
  const RayPlan plan = make_ray_plan(grid, optical_properties(grid), kLight, kAll, false, 2);
  const toml::table t = ray_plan_table(plan);
  EXPECT_EQ(t["max_depth"].value<int64_t>(), 2);
  EXPECT_EQ(t["ray_types"]["primary"]["run"].value<bool>(), true);
  EXPECT_EQ(t["ray_types"]["refraction"]["run"].value<bool>(), false);
  EXPECT_NE(t["ray_types"]["refraction"]["reason"].value<std::string>()->find("transparent"), std::string::npos);
  EXPECT_EQ(t["ray_types"]["shadow"]["bounces"][1].value<int64_t>(), 2);
  // run.json spells the channels and passes as it always has.
  const toml::table room_table =
      ray_plan_table(make_ray_plan(room(), optical_properties(room()), kLight, kAll, false, 3));
  std::vector<std::string> channels, passes;
  for (const auto& c : *room_table["gbuffer_channels"].as_array()) channels.push_back(*c.value<std::string>());
  for (const auto& p : *room_table["passes"].as_array()) passes.push_back(*p.value<std::string>());
  EXPECT_EQ(channels, (std::vector<std::string>{"depth", "normal", "diffuse", "specular", "shininess", "mirror",
                                                "transparency", "ior"}));
  EXPECT_EQ(passes, (std::vector<std::string>{"gbuffer", "shading", "ray_init", "composite"}));
}

// A scene without glass does no refraction work at all: the tree has no refraction set.
TEST(RayPlan, SceneWithoutGlassCastsNoRefractionRays) {
  Scene s = room();
  std::vector<OpticalProperties> optics = optical_properties(s);
  for (std::size_t i = 0; i < s.materials.size(); ++i)
    if (s.materials[i].name == "glass") {  // the sphere made opaque
      MaterialOverride o;
      o.transmission = glm::vec3(0.f);
      o.mirror = glm::vec3(0.f);
      optics[i] = apply_override(optics[i], o);
    }
  const RayPlan plan = make_ray_plan(s, optics, default_room_light(), kAll, false, 3);
  EXPECT_FALSE(plan.runs(RayType::refraction));
  EXPECT_TRUE(plan.runs(RayType::reflection));
  const WhittedTracer tracer(s, optics, default_room_light(), whitted_params(plan, ShadingConfig{}));
  auto caster = make_reference_caster("embree-packet8");
  caster->build(s);
  const RayTree tree = trace_ray_tree(*caster, tracer, PinholeCamera(default_room_camera(), 64, 48));
  for (const RayTreeSet& set : tree.sets) EXPECT_NE(set.type, RayType::refraction);
  EXPECT_TRUE(tree.find(RayType::reflection, 2).has_value());
  EXPECT_FALSE(tree.find(RayType::reflection, 3).has_value());
}

}  // namespace
}  // namespace oqbench
