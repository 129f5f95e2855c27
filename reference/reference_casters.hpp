#pragma once
// The reference methods by name: "embree-single", "embree-packet4", "embree-packet8",
// "embree-packet16" (EmbreeCaster) and "truth" (TruthCaster).
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/ray_caster.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

std::vector<std::string> reference_caster_names();

struct ReferenceOptions {
  // Embree's RTC_SCENE_FLAG_ROBUST (see EmbreeCaster): correct at the extremes, up to ~30%
  // slower; false = Embree's default mode.
  bool embree_robust = true;
  // The Embree device's ISA (embree_device.hpp): "auto" (the CPU's best) or "sse2", "sse4.2",
  // "avx", "avx2", "avx512", to run a narrower ISA's kernels on any machine.
  std::string embree_isa = "auto";
  // The ground truth's BVH.
  BvhBuildParams truth_bvh;
  // The GL traversal kernels (reference/gl_kernels, made by bench/method_registry): their BVH's
  // leaf size (0: the OQ method's [oq] max_leaf_triangles) and whether they count their box and
  // triangle tests.
  int gl_max_leaf_triangles = 0;
  bool gl_count_work = true;
};

// Throws InputError "unknown reference method 'x' (known: ...)" for an unknown name.
std::unique_ptr<RayCaster> make_reference_caster(std::string_view name, const ReferenceOptions& options = {});

// Version of the Embree library in use, e.g. "3.13.5" (from the device, so it is the runtime's).
std::string embree_version();

}  // namespace oqbench
