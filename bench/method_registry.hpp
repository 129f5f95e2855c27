#pragma once
// Methods by name: the Embree tracers and the ground truth (reference/) and the OQ method.
#include "bench/config.hpp"
#include "renderer/core/ray_caster.hpp"

#include <memory>
#include <string>
#include <vector>

namespace oqbench {

std::vector<std::string> method_names();
// Throws InputError "run.methods: unknown method 'x' (known: ...)" for an unknown name.
std::unique_ptr<RayCaster> make_method(const std::string& name, const BenchConfig& config);

}  // namespace oqbench
