#include "bench/ray_plan.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace oqbench {

namespace {

std::string join(const std::vector<std::string>& v) { return fmt::format("{}", fmt::join(v, ", ")); }

}  // namespace

RayPlan make_ray_plan(const Scene& scene, std::span<const OpticalProperties> optics,
                      const std::optional<glm::vec3>& light, const std::vector<std::string>& requested,
                      bool explicit_request, int max_depth) {
  if (optics.size() != scene.materials.size())
    throw std::invalid_argument("make_ray_plan: one OpticalProperties per material expected");
  RayPlan plan;
  plan.max_depth = std::max(0, max_depth);
  for (RayType t : kAllRayTypes) plan.types[std::size_t(t)].type = t;
  for (const std::string& name : requested)
    if (const auto t = ray_type_from_name(name)) plan.types[std::size_t(*t)].requested = true;

  // Only materials that some triangle uses count.
  std::vector<bool> used(scene.materials.size(), false);
  for (std::uint32_t id : scene.material_ids)
    if (id < used.size()) used[id] = true;
  std::vector<std::string> lit, mirrors, transparent, internal;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = scene.materials[i];
    const OpticalProperties& o = optics[i];
    if (takes_direct_light(m, o)) lit.push_back(m.name);
    if (o.reflective) mirrors.push_back(m.name);
    if (o.refractive) transparent.push_back(m.name);
    if (o.refractive && o.ior != 1.f && !o.reflective) internal.push_back(m.name);
  }

  RayTypePlan& primary = plan.types[std::size_t(RayType::primary)];
  primary.producible = true;
  primary.sources = {"camera"};

  RayTypePlan& shadow = plan.types[std::size_t(RayType::shadow)];
  shadow.last_bounce = plan.max_depth;
  if (!light)
    shadow.reason = "the scene has no point light";
  else if (lit.empty())
    shadow.reason = "no material takes direct light (Kd = 0 and no Ks highlight)";
  else {
    shadow.producible = true;
    shadow.sources = {"light"};
  }

  RayTypePlan& refraction = plan.types[std::size_t(RayType::refraction)];
  refraction.last_bounce = plan.max_depth - 1;
  if (transparent.empty())
    refraction.reason = "no transparent material (MTL illum 4/6/7/9 or d < 1, or a [shading.materials] transmission)";
  else if (plan.max_depth == 0)
    refraction.reason = "render.max_depth = 0";
  else {
    refraction.producible = true;
    refraction.sources = transparent;
  }
  refraction.run = refraction.requested && refraction.producible;

  RayTypePlan& reflection = plan.types[std::size_t(RayType::reflection)];
  reflection.last_bounce = plan.max_depth - 1;
  // Refracted rays inside a material of ior > 1 reflect totally beyond the critical angle.
  std::vector<std::string> reflecting = mirrors;
  if (refraction.run)
    for (const auto& n : internal) reflecting.push_back(n + " (total internal reflection)");
  if (reflecting.empty())
    reflection.reason =
        "no material with mirror weight (MTL illum 3-7 with Ks > 0, a Fresnel-weighted "
        "transparent material with Ni != 1, or a [shading.materials] mirror)";
  else if (plan.max_depth == 0)
    reflection.reason = "render.max_depth = 0";
  else {
    reflection.producible = true;
    reflection.sources = reflecting;
  }

  for (RayTypePlan& t : plan.types) {
    t.run = t.requested && t.producible;
    if (t.run) continue;
    if (t.producible) {
      t.reason = fmt::format("not in run.ray_types (the scene could produce it: {})", join(t.sources));
    } else if (t.requested && explicit_request) {
      plan.warnings.push_back(
          fmt::format("run.ray_types asks for '{}' rays, but scene '{}' cannot produce any: {}; its rows show 0 rays",
                      ray_type_name(t.type), scene.name, t.reason));
    }
  }

  plan.gbuffer_channels = {"depth", "normal", "diffuse", "specular", "shininess"};
  if (plan.runs(RayType::reflection)) plan.gbuffer_channels.push_back("mirror");
  if (plan.runs(RayType::refraction)) {
    plan.gbuffer_channels.push_back("transparency");
    plan.gbuffer_channels.push_back("ior");
  }
  plan.passes = {"gbuffer", "shading"};
  if (plan.runs(RayType::shadow) || plan.runs(RayType::reflection) || plan.runs(RayType::refraction))
    plan.passes.push_back("ray_init");
  if (plan.runs(RayType::reflection) || plan.runs(RayType::refraction)) plan.passes.push_back("composite");
  return plan;
}

toml::table ray_plan_table(const RayPlan& plan) {
  auto strings = [](const std::vector<std::string>& v) {
    toml::array a;
    for (const auto& s : v) a.push_back(s);
    return a;
  };
  toml::table types;
  for (const RayTypePlan& t : plan.types) {
    toml::table e;
    e.insert("run", t.run);
    e.insert("requested", t.requested);
    e.insert("producible", t.producible);
    e.insert("bounces", toml::array{t.first_bounce, t.last_bounce});
    e.insert("reason", t.reason);
    e.insert("sources", strings(t.sources));
    types.insert(std::string(ray_type_name(t.type)), std::move(e));
  }
  toml::table out;
  out.insert("max_depth", plan.max_depth);
  out.insert("ray_types", std::move(types));
  out.insert("gbuffer_channels", strings(plan.gbuffer_channels));
  out.insert("passes", strings(plan.passes));
  out.insert("warnings", strings(plan.warnings));
  return out;
}

}  // namespace oqbench
