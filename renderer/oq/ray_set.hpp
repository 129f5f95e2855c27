#pragma once
// A set of rays the OQ method casts with its own query-pair hierarchy, kept across frames: one per
// ray type, bounce level and sample index (the RaySet a cast names), closest or any hit, camera or texture rays,
// and who initialised the rays: the caller of a cast, or the frame path on the GPU (whose shadow
// rays are not those of a trace_occluded of the same bounce). Listed in key order: the caller's
// sets first, each kind by RayType, then bounce.
#include "renderer/core/ray_set.hpp"
#include "renderer/core/ray_type.hpp"
#include "renderer/oq/pairing/pairing_counters.hpp"
#include "renderer/oq/passes/pair_programs.hpp"

#include <compare>
#include <cstddef>
#include <string>

namespace oqbench::oq {

// Where a set's rays are initialised.
enum class RayInit {
  Caller,    // by the caller of a cast: the camera's rays (trace_primary, made in the pair shaders) or
             // a RayImage uploaded from the CPU (trace_closest, trace_occluded)
  FrameGpu,  // by the frame path's init passes on the GPU (render_frame: ray_init, reflect_init,
             // reflect_shadow_init), read by the pairing straight from their textures
};

struct RaySetKey {
  RayInit init = RayInit::Caller;
  RayType type = RayType::primary;
  int bounce = 0;
  bool any_hit = false;
  RaySource source = RaySource::Textures;
  int sample = 0;  // of an ao or diffuse set (RaySet::sample)
  auto operator<=>(const RaySetKey&) const = default;

  // trace_primary's set: the camera's rays, closest hit.
  static RaySetKey camera() { return {RayInit::Caller, RayType::primary, 0, false, RaySource::Camera}; }
  // The set of a trace_closest (any_hit false) or trace_occluded (any_hit true) call.
  static RaySetKey cast(RaySet set, bool any_hit) {
    return {RayInit::Caller, set.type, set.bounce, any_hit, RaySource::Textures, set.sample};
  }
  // The frame path's shadow rays (any hit): bounce 0 from the primary surface, k + 1 at the hits of
  // reflection bounce k.
  static RaySetKey frame_shadows(int bounce) {
    return {RayInit::FrameGpu, RayType::shadow, bounce, true, RaySource::Textures};
  }
  // The frame path's reflection rays of bounce k (closest hit).
  static RaySetKey frame_reflections(int bounce) {
    return {RayInit::FrameGpu, RayType::reflection, bounce, false, RaySource::Textures};
  }
};

// The set's name in diagnostics: the ray type's name ("primary", "shadow", "reflection",
// "refraction"; "ao:3", "diffuse:0" with the sample index) for the caller's sets, "frame:" and the ray type's name for the frame path's
// ("frame:shadow", "frame:reflection").
std::string ray_set_name(const RaySetKey& key);

// What OqMethod::ray_sets() reports about one set (diagnostics and tests).
struct RaySetInfo {
  RaySetKey key;
  int width = 0, height = 0;  // its SPH and hit target
  int frames = 0;             // casts since it was created (or its resolution changed)
  PairingCounters last;       // of its last cast
  // The box tests of its last cast's query pass, as the CPU counts them (GlPairPasses::
  // query_box_tests: the rays on the query_stride grid; 0 with gpu_counters).
  std::uint64_t query_box_tests = 0;
  std::size_t qph_pairs = 0, qph_leaves = 0;
  std::size_t live_patches = 0;     // patches with a live ray in its last cast
  unsigned ray_origin_texture = 0;  // GL name of the origin texture its last cast read (0: camera)
};

}  // namespace oqbench::oq
