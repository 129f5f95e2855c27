#pragma once
// A run's ray plan (renderer/plan/ray_plan.hpp) as run.json writes it.
#include "renderer/core/sampled_rays.hpp"
#include "renderer/plan/ray_plan.hpp"

#include <toml++/toml.h>

namespace oqbench {

// {max_depth, gbuffer_channels, passes, warnings,
//  ray_types: {<type>: {run, requested, producible, bounces: [first, last], reason, sources}}};
// ao and diffuse also with their samples, ao with the radius `sampled` resolved (the float's
// shortest decimal form).
toml::table ray_plan_table(const RayPlan& plan, const SampledRayParams& sampled = {});

}  // namespace oqbench
