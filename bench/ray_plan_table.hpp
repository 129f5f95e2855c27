#pragma once
// A run's ray plan (renderer/plan/ray_plan.hpp) as run.json writes it.
#include "renderer/plan/ray_plan.hpp"

#include <toml++/toml.h>

namespace oqbench {

// {max_depth, gbuffer_channels, passes, warnings,
//  ray_types: {<type>: {run, requested, producible, bounces: [first, last], reason, sources}}}.
toml::table ray_plan_table(const RayPlan& plan);

}  // namespace oqbench
