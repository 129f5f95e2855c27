#include "renderer/oq/pairing/split_criterion.hpp"

namespace oqbench::oq {

std::string_view split_criterion_name(SplitCriterion c) {
  return c == SplitCriterion::RelativeArea ? "relative_area" : "first_sph";
}

std::optional<SplitCriterion> parse_split_criterion(std::string_view name) {
  if (name == "relative_area") return SplitCriterion::RelativeArea;
  if (name == "first_sph") return SplitCriterion::FirstSph;
  return std::nullopt;
}

SplitChoice choose_split(SplitCriterion criterion, const BvhNode& node, float root_area,
                         const ScreenPatchHierarchy& sph, std::size_t patch) {
  const bool node_leaf = node.leaf();
  const bool patch_leaf = sph.is_leaf(patch);
  if (node_leaf && patch_leaf) return SplitChoice::None;
  if (node_leaf) return SplitChoice::Sph;
  if (patch_leaf) return SplitChoice::Bvh;
  if (criterion == SplitCriterion::FirstSph) return SplitChoice::Sph;
  const double box = root_area > 0.f ? double(node.bounds().area()) / double(root_area) : 1.0;
  const double screen = double(sph.patch(patch).pixels()) / (double(sph.width()) * double(sph.height()));
  return box >= screen ? SplitChoice::Bvh : SplitChoice::Sph;
}

}  // namespace oqbench::oq
