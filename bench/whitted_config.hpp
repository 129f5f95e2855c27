#pragma once
// The [shading] section of a config: what the Whitted tracer needs besides [render] max_depth.
//
//   [shading]
//   environment = [0.05, 0.05, 0.08]  # radiance of secondary rays that leave the scene
//                                     # (default: the background colour of missed primary rays)
//   min_throughput = 0.001            # a ray whose weight falls below this in every channel is
//                                     # not cast (its contribution is below 8-bit resolution)
//   refraction = "front_and_back"     # or "front_only": rays leaving an object are not refracted
//                                     # (the thesis's limit; an approximation, measured)
//   [shading.materials.<name>]        # override the MTL mapping of one material of the scene
//   mirror = 0.9                      # reflection weight: a number or [r, g, b] in [0, 1]
//   transmission = [0.9, 0.9, 0.9]    # refraction weight: a number or [r, g, b] in [0, 1]
//   ior = 1.5                         # index of refraction, > 0
//   fresnel = true                    # weight reflection/refraction by the Fresnel equations
//   direct = 1.0                      # weight of the surface's own Phong term, in [0, 1]
#include "bench/config_site.hpp"
#include "bench/config_table.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/core/shading_params.hpp"
#include "renderer/plan/ray_plan.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <glm/glm.hpp>

#include <map>
#include <string>
#include <vector>

namespace oqbench {

struct ShadingConfig {
  glm::vec3 environment = kBackground;
  float min_throughput = 1e-3f;
  bool refract_exits = true;                          // refraction = "front_and_back"
  std::map<std::string, MaterialOverride> materials;  // by material name
  ConfigSite materials_site;                          // [shading.materials], for its names
};

// Reads and checks the [shading] table, the overrides of every material it names included.
ShadingConfig parse_shading_config(ConfigTable& shading);
// The material names are checked against the scene once it is loaded: a name that is not one of
// its materials is an InputError naming the key and listing them.
void check_shading_materials(const ShadingConfig& config, const Scene& scene);

// The optical properties of every scene material: the MTL mapping, then the config's overrides.
std::vector<OpticalProperties> scene_optics(const Scene& scene, const ShadingConfig& config);

// The Whitted tracer's parameters for a run: the ray types the plan runs, its depth, and the
// [shading] settings.
WhittedParams whitted_params(const RayPlan& plan, const ShadingConfig& shading, float ray_offset_scale = 1.f);

}  // namespace oqbench
