#include "bench/whitted_config.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace oqbench {

namespace {

// A colour weight: a number (grey) or [r, g, b], every channel in [0, 1].
glm::vec3 get_weight(ConfigTable& t, std::string_view key) {
  glm::vec3 v;
  try {
    v = glm::vec3(float(t.get_double(key, 0.0)));
  } catch (const InputError&) {
    try {
      v = t.get_vec3(key, glm::vec3(0.f));
    } catch (const InputError&) {
      t.fail(key, "expected a number or an array of 3 numbers, like 0.9 or [0.9, 0.8, 0.7]");
    }
  }
  for (int i = 0; i < 3; ++i)
    if (!(v[i] >= 0.f && v[i] <= 1.f)) t.fail(key, fmt::format("{} is out of range [0, 1]", v[i]));
  return v;
}

MaterialOverride parse_override(ConfigTable& t) {
  MaterialOverride o;
  if (t.has("mirror")) o.mirror = get_weight(t, "mirror");
  if (t.has("transmission")) o.transmission = get_weight(t, "transmission");
  if (t.has("ior")) {
    const double ior = t.get_double("ior", 1.0);
    if (!(ior > 0.0 && ior <= 10.0)) t.fail("ior", fmt::format("{} is out of range (0, 10]", ior));
    o.ior = float(ior);
  }
  if (t.has("direct")) {
    const double d = t.get_double("direct", 1.0);
    if (!(d >= 0.0 && d <= 1.0)) t.fail("direct", fmt::format("{} is out of range [0, 1]", d));
    o.direct = float(d);
  }
  if (t.has("fresnel")) o.fresnel = t.get_bool("fresnel", false);
  t.finish();
  return o;
}

}  // namespace

ShadingConfig parse_shading_config(ConfigTable& t) {
  ShadingConfig c;
  c.environment = t.get_vec3("environment", c.environment);
  for (int i = 0; i < 3; ++i)
    if (!(c.environment[i] >= 0.f)) t.fail("environment", "expected non-negative numbers");
  const double mt = t.get_double("min_throughput", c.min_throughput);
  if (!(mt >= 0.0 && mt < 1.0)) t.fail("min_throughput", fmt::format("{} is out of range [0, 1)", mt));
  c.min_throughput = float(mt);
  const std::string faces = t.get_string("refraction", "front_and_back");
  if (faces != "front_and_back" && faces != "front_only")
    t.fail("refraction", fmt::format("'{}': expected \"front_and_back\" or \"front_only\"", faces));
  c.refract_exits = faces == "front_and_back";
  if (auto mats = t.table("materials")) {
    for (const std::string& name : mats->keys()) {
      std::optional<ConfigTable> m = mats->table(name);
      c.materials[name] = parse_override(*m);
    }
    c.materials_site = mats->site();
  }
  t.finish();
  return c;
}

void check_shading_materials(const ShadingConfig& config, const Scene& scene) {
  for (const auto& entry : config.materials) {
    const std::string& name = entry.first;  // not a structured binding: clang 14 cannot capture one
    const bool known =
        std::any_of(scene.materials.begin(), scene.materials.end(), [&](const Material& m) { return m.name == name; });
    if (known) continue;
    std::vector<std::string> names;
    for (const Material& m : scene.materials) names.push_back(m.name);
    throw InputError(fmt::format("{}: {}: not a material of scene '{}' (its materials: {})",
                                 config.materials_site.where(name), config.materials_site.key_path(name), scene.name,
                                 fmt::join(names, ", ")));
  }
}

std::vector<OpticalProperties> scene_optics(const Scene& scene, const ShadingConfig& config) {
  std::vector<OpticalProperties> out = optical_properties(scene);
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (auto it = config.materials.find(scene.materials[i].name); it != config.materials.end())
      out[i] = apply_override(out[i], it->second);
  return out;
}

WhittedParams whitted_params(const RayPlan& plan, const ShadingConfig& shading, float ray_offset_scale) {
  WhittedParams p;
  p.max_depth = plan.max_depth;
  p.shadows = plan.runs(RayType::shadow);
  p.reflection = plan.runs(RayType::reflection);
  p.refraction = plan.runs(RayType::refraction);
  p.min_throughput = shading.min_throughput;
  p.refract_exits = shading.refract_exits;
  p.environment = shading.environment;
  p.ray_offset_scale = ray_offset_scale;
  return p;
}

}  // namespace oqbench
