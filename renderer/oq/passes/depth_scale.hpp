#pragma once
// How the pair passes store a hit distance t in their 32-bit float depth buffer: as t * 2^-k, exact
// in float (a power of two), with 2^k >= 2 x the largest distance a hit can have, so every hit
// distance maps into [0, 0.5] and the depth test compares the float t itself
// (GlPairPasses::set_depth_scale).
namespace oqbench::oq {

// 2^-k with 2^k >= 2 * max_distance (so every hit distance maps into [0, 0.5] exactly); 1 for a
// distance that is not positive and finite.
float depth_scale_for(double max_distance);

}  // namespace oqbench::oq
