#pragma once
// A human-readable summary of a loaded scene (what the runner prints before a benchmark):
// triangle, degenerate and vertex counts, bounds, the kinds of materials, and the warnings.
#include "renderer/core/scene.hpp"

#include <cstddef>
#include <string>

namespace oqbench {

// "1234567" -> "1,234,567".
std::string group_thousands(std::size_t n);

// What a material does for the ray types: transparent (d < 1, or illum 4, 6, 7 or 9: refraction /
// glass models), mirror (illum 3 or 5 with some Ks), emissive (Ke > 0).
bool is_transparent(const Material& m);
bool is_mirror(const Material& m);
bool is_emissive(const Material& m);

// Several lines, each ending in '\n'; `stats` as returned by scene.stats().
std::string scene_summary(const Scene& scene, const SceneStats& stats);

}  // namespace oqbench
