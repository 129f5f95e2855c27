#pragma once
// The reference methods by name: "embree-single", "embree-packet4", "embree-packet8",
// "embree-packet16" (EmbreeCaster) and "truth" (TruthCaster).
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray_caster.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace oq {

std::vector<std::string> reference_caster_names();

// Throws InputError "unknown reference method 'x' (known: ...)" for an unknown name.
std::unique_ptr<RayCaster> make_reference_caster(std::string_view name);

// The ground truth over a Bvh built with `params` (make_reference_caster("truth") uses the defaults).
std::unique_ptr<RayCaster> make_truth_caster(const BvhBuildParams& params);

// Version of the Embree library in use, e.g. "3.13.5" (from the device, so it is the runtime's).
std::string embree_version();

}  // namespace oq
