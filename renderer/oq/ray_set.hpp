#pragma once
// A set of rays the OQ method casts with its own query-pair hierarchy, kept across frames: one per
// ray type and bounce level (the RaySet a cast names), closest or any hit, camera or texture
// rays. Names in use: "primary" (trace_primary), the ray type names of RaySet ("shadow",
// "reflection", "refraction"; from trace_closest / trace_occluded), and the frame path's own
// "frame:shadow" and "frame:reflection".
#include "renderer/oq/pairing/pairing.hpp"
#include "renderer/oq/passes/pair_programs.hpp"

#include <compare>
#include <cstddef>
#include <string>

namespace oqbench::oq {

struct RaySetKey {
  std::string type;
  int bounce = 0;
  bool any_hit = false;
  RaySource source = RaySource::Textures;
  auto operator<=>(const RaySetKey&) const = default;
};

// What OqMethod::ray_sets() reports about one set (diagnostics and tests).
struct RaySetInfo {
  RaySetKey key;
  int width = 0, height = 0;  // its SPH and hit target
  int frames = 0;             // casts since it was created (or its resolution changed)
  PairingCounters last;       // of its last cast
  std::size_t qph_pairs = 0, qph_leaves = 0;
  std::size_t live_patches = 0;     // patches with a live ray in its last cast
  unsigned ray_origin_texture = 0;  // GL name of the origin texture its last cast read (0: camera)
};

}  // namespace oqbench::oq
