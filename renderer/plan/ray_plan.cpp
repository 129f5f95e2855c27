#include "renderer/plan/ray_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace oqbench {

namespace {

std::string join(const std::vector<std::string>& v) { return fmt::format("{}", fmt::join(v, ", ")); }

// What the materials that some triangle uses do, by name.
struct MaterialRoles {
  std::vector<std::string> lit, mirrors, transparent, internal;  // internal: may reflect totally inside
};

MaterialRoles material_roles(const Scene& scene, std::span<const OpticalProperties> optics) {
  std::vector<bool> used(scene.materials.size(), false);
  for (std::uint32_t id : scene.material_ids)
    if (id < used.size()) used[id] = true;
  MaterialRoles r;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = scene.materials[i];
    const OpticalProperties& o = optics[i];
    if (takes_direct_light(m, o)) r.lit.push_back(m.name);
    if (o.reflective) r.mirrors.push_back(m.name);
    if (o.refractive) r.transparent.push_back(m.name);
    if (o.refractive && o.ior != 1.f && !o.reflective) r.internal.push_back(m.name);
  }
  return r;
}

void plan_shadow(RayTypePlan& shadow, const MaterialRoles& roles, bool has_light, int max_depth) {
  shadow.last_bounce = max_depth;
  if (!has_light)
    shadow.reason = "the scene has no point light";
  else if (roles.lit.empty())
    shadow.reason = "no material takes direct light (Kd = 0 and no Ks highlight)";
  else {
    shadow.producible = true;
    shadow.sources = {"light"};
  }
}

void plan_refraction(RayTypePlan& refraction, const MaterialRoles& roles, int max_depth) {
  refraction.last_bounce = max_depth - 1;
  if (roles.transparent.empty())
    refraction.reason = "no transparent material (MTL illum 4/6/7/9 or d < 1, or a [shading.materials] transmission)";
  else if (max_depth == 0)
    refraction.reason = "render.max_depth = 0";
  else {
    refraction.producible = true;
    refraction.sources = roles.transparent;
  }
  refraction.run = refraction.requested && refraction.producible;
}

// After plan_refraction: refracted rays inside a material of ior > 1 reflect totally beyond the
// critical angle.
void plan_reflection(RayTypePlan& reflection, const RayTypePlan& refraction, const MaterialRoles& roles,
                     int max_depth) {
  reflection.last_bounce = max_depth - 1;
  std::vector<std::string> reflecting = roles.mirrors;
  if (refraction.run)
    for (const auto& n : roles.internal) reflecting.push_back(n + " (total internal reflection)");
  if (reflecting.empty())
    reflection.reason =
        "no material with mirror weight (MTL illum 3-7 with Ks > 0, a Fresnel-weighted "
        "transparent material with Ni != 1, or a [shading.materials] mirror)";
  else if (max_depth == 0)
    reflection.reason = "render.max_depth = 0";
  else {
    reflection.producible = true;
    reflection.sources = reflecting;
  }
}

// AO and diffuse rays leave every primary hit: only a sample count of 0 stops them.
void plan_sampled(RayTypePlan& t, int samples) {
  if (samples <= 0) {
    t.reason = fmt::format("render.{}_samples = 0", ray_type_name(t.type));
    return;
  }
  t.producible = true;
  t.sources = {"camera"};
  t.samples = samples;
}

// Which types run, why the others do not, and a warning for each explicit request in vain.
void settle_types(RayPlan& plan, const Scene& scene, bool explicit_request) {
  for (RayTypePlan& t : plan.types) {
    t.run = t.requested && t.producible;
    if (!t.run) t.samples = 0;
    if (t.run) continue;
    if (t.producible) {
      t.reason = fmt::format("not in run.ray_types (the scene could produce it: {})", join(t.sources));
    } else if (t.requested && explicit_request) {
      plan.warnings.push_back(
          fmt::format("run.ray_types asks for '{}' rays, but scene '{}' cannot produce any: {}; its rows show 0 rays",
                      ray_type_name(t.type), scene.name, t.reason));
    }
  }
}

void plan_raster(RayPlan& plan) {
  using C = GBufferChannel;
  plan.gbuffer_channels = {C::depth, C::normal, C::diffuse, C::specular, C::shininess};
  if (plan.runs(RayType::reflection)) plan.gbuffer_channels.push_back(C::mirror);
  if (plan.runs(RayType::refraction)) {
    plan.gbuffer_channels.push_back(C::transparency);
    plan.gbuffer_channels.push_back(C::ior);
  }
  plan.passes = {RenderPass::gbuffer, RenderPass::shading};
  if (plan.runs(RayType::shadow) || plan.runs(RayType::reflection) || plan.runs(RayType::refraction))
    plan.passes.push_back(RenderPass::ray_init);
  if (plan.runs(RayType::reflection) || plan.runs(RayType::refraction)) plan.passes.push_back(RenderPass::composite);
}

}  // namespace

RayPlan make_ray_plan(const Scene& scene, std::span<const OpticalProperties> optics,
                      const std::optional<glm::vec3>& light, std::span<const RayType> requested, bool explicit_request,
                      int max_depth, const SampleCounts& samples) {
  if (optics.size() != scene.materials.size())
    throw std::invalid_argument("make_ray_plan: one OpticalProperties per material expected");
  RayPlan plan;
  plan.max_depth = std::max(0, max_depth);
  for (RayType t : kAllRayTypes) plan.types[std::size_t(t)].type = t;
  for (RayType t : requested) plan.types[std::size_t(t)].requested = true;

  const MaterialRoles roles = material_roles(scene, optics);
  RayTypePlan& primary = plan.types[std::size_t(RayType::primary)];
  primary.producible = true;
  primary.sources = {"camera"};
  plan_shadow(plan.types[std::size_t(RayType::shadow)], roles, light.has_value(), plan.max_depth);
  RayTypePlan& refraction = plan.types[std::size_t(RayType::refraction)];
  plan_refraction(refraction, roles, plan.max_depth);
  plan_reflection(plan.types[std::size_t(RayType::reflection)], refraction, roles, plan.max_depth);
  plan_sampled(plan.types[std::size_t(RayType::ao)], samples.ao);
  plan_sampled(plan.types[std::size_t(RayType::diffuse)], samples.diffuse);
  settle_types(plan, scene, explicit_request);
  plan_raster(plan);
  return plan;
}

}  // namespace oqbench
