#pragma once
// Methods by name: the Embree tracers and the ground truth (reference/) and the OQ method.
#include "bench/config.hpp"
#include "renderer/core/ray_caster.hpp"

#include <memory>
#include <string>
#include <vector>

namespace oqbench {

// The names run.methods may give (checked when the config is read, bench/config.cpp).
std::vector<std::string> method_names();
// The method `name`, one of method_names().
std::unique_ptr<RayCaster> make_method(const std::string& name, const BenchConfig& config);

}  // namespace oqbench
