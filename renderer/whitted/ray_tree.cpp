#include "renderer/whitted/ray_tree.hpp"

#include <algorithm>
#include <stdexcept>

namespace oqbench {

std::optional<std::size_t> RayTree::find(RayType type, int bounce) const {
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (sets[i].type == type && sets[i].bounce == bounce) return i;
  return std::nullopt;
}

int RayTree::max_bounce() const {
  int b = 0;
  for (const RayTreeSet& s : sets) b = std::max(b, s.bounce);
  return b;
}

void RayTreeResults::resize_for(const RayTree& tree) {
  hits.resize(tree.sets.size());
  occluded.resize(tree.sets.size());
}

void trace_set(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree, std::size_t index,
               RayTreeResults& results, FrameStats& stats) {
  if (index >= tree.sets.size()) throw std::out_of_range("trace_set: no such ray set");
  results.resize_for(tree);
  const RayTreeSet& s = tree.sets[index];
  const std::size_t n = s.rays.rays.size();
  if (s.camera) {
    results.hits[index].assign(n, Hit{});
    caster.trace_primary(camera, results.hits[index], stats);
  } else if (s.occlusion()) {
    results.occluded[index].assign(n, 0);
    caster.trace_occluded(s.ray_set(), s.rays, results.occluded[index], stats);
  } else {
    results.hits[index].assign(n, Hit{});
    caster.trace_closest(s.ray_set(), s.rays, results.hits[index], stats);
  }
}

std::uint64_t set_hits(const RayTree& tree, std::size_t index, const RayTreeResults& r) {
  const RayTreeSet& s = tree.sets.at(index);
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < s.rays.rays.size(); ++i) {
    if (!s.rays.rays[i].active()) continue;
    n += s.occlusion() ? (r.occluded.at(index).at(i) != 0) : r.hits.at(index).at(i).hit();
  }
  return n;
}

double set_agreement(const RayTree& tree, std::size_t index, const RayTreeResults& a, const RayTreeResults& b) {
  const RayTreeSet& s = tree.sets.at(index);
  std::size_t active = 0, agree = 0;
  for (std::size_t i = 0; i < s.rays.rays.size(); ++i) {
    if (!s.rays.rays[i].active()) continue;
    ++active;
    if (s.occlusion())
      agree += (a.occluded.at(index).at(i) != 0) == (b.occluded.at(index).at(i) != 0);
    else
      agree += a.hits.at(index).at(i).prim == b.hits.at(index).at(i).prim;
  }
  return active == 0 ? 1.0 : double(agree) / double(active);
}

}  // namespace oqbench
