#pragma once
// Which hierarchy a visible query pair is split in (thesis 4.4.1), and the termination criterion
// (4.4.2): a pair is terminal when its BVH node is a leaf and its patch is an SPH leaf.
//
// "Relative" (the thesis leaves it open; this is the definition oqbench uses):
//   relative box area   = SA(node box) / SA(BVH root box)      (1 when the root box has no area)
//   relative patch area = pixels(patch) / pixels(whole image)
// RelativeArea splits the BVH node when its relative box area is at least the relative patch area,
// otherwise the patch, so that patch size tracks box size. FirstSph splits the patch until it is an
// SPH leaf, then the node. Either falls back to the other hierarchy when one is at its leaf.
#include "renderer/bvh/bvh.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace oqbench::oq {

enum class SplitCriterion { RelativeArea, FirstSph };
enum class SplitChoice { None, Bvh, Sph };  // None: the pair is terminal

std::string_view split_criterion_name(SplitCriterion c);  // "relative_area" / "first_sph"
std::optional<SplitCriterion> parse_split_criterion(std::string_view name);

// `root_area` is SA(BVH root box).
SplitChoice choose_split(SplitCriterion criterion, const BvhNode& node, float root_area,
                         const ScreenPatchHierarchy& sph, std::size_t patch);

}  // namespace oqbench::oq
