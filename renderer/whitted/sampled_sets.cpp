#include "renderer/whitted/sampled_sets.hpp"

#include "renderer/core/sampled_images.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <stdexcept>

namespace oqbench {

namespace {

RayTreeSet sampled_set(const RayTree& tree, std::size_t primary, const Scene& scene, const std::vector<Hit>& hits,
                       RayType type, int sample, const SampledRayParams& params, float diagonal, float offset_scale) {
  RayTreeSet s;
  s.type = type;
  s.bounce = 0;
  s.sample = sample;
  s.layers = 1;
  s.rays = RayImage(tree.width, tree.height);
  const RayImage& eyes = tree.sets[primary].rays;
  const float tfar = type == RayType::ao ? params.ao_radius : kInfinity;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, s.rays.rays.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          if (eyes.rays[i].active())
            s.rays.rays[i] =
                sampled_ray(scene, hits[i], eyes.rays[i].org, sample, i, params.spec, tfar, diagonal, offset_scale);
      });
  s.active = s.rays.active_count();
  return s;
}

}  // namespace

void add_sampled_sets(RayTree& tree, const Scene& scene, const RayTreeResults& feed, const SampledRayParams& params,
                      float offset_scale) {
  if (params.ao_samples <= 0 && params.diffuse_samples <= 0) return;
  const std::optional<std::size_t> primary = tree.find(RayType::primary, 0);
  if (!primary || *primary >= feed.hits.size() || feed.hits[*primary].size() != tree.pixels() ||
      tree.sets[*primary].layers != 1)
    throw std::invalid_argument("add_sampled_sets: the tree's primary set and its hits are needed");
  if (params.ao_samples > 0 && !(params.ao_radius > 0.f))
    throw std::invalid_argument("add_sampled_sets: the AO radius must be positive");
  const float diagonal = scene.bounds().diagonal();
  const std::vector<Hit>& hits = feed.hits[*primary];
  for (int k = 0; k < params.ao_samples; ++k)
    tree.sets.push_back(sampled_set(tree, *primary, scene, hits, RayType::ao, k, params, diagonal, offset_scale));
  for (int k = 0; k < params.diffuse_samples; ++k)
    tree.sets.push_back(sampled_set(tree, *primary, scene, hits, RayType::diffuse, k, params, diagonal, offset_scale));
}

std::vector<std::size_t> sampled_sets(const RayTree& tree, RayType type) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < tree.sets.size(); ++i)
    if (tree.sets[i].type == type && tree.sets[i].sampled()) out.push_back(i);
  return out;
}

void trace_sampled_sets(RayCaster& caster, const PinholeCamera& camera, const RayTree& tree, RayTreeResults& results) {
  results.resize_for(tree);
  for (std::size_t i = 0; i < tree.sets.size(); ++i)
    if (tree.sets[i].sampled()) {
      FrameStats ignored;
      trace_set(caster, camera, tree, i, results, ignored);
    }
}

RgbImage sampled_image(const RayTree& tree, const RayTreeResults& results, RayType type) {
  const std::vector<std::size_t> sets = sampled_sets(tree, type);
  if (sets.empty()) return {};
  std::vector<const RayImage*> rays;
  std::vector<const std::vector<std::uint8_t>*> occluded;
  std::vector<const std::vector<Hit>*> hits;
  for (std::size_t i : sets) {
    rays.push_back(&tree.sets[i].rays);
    if (type == RayType::ao)
      occluded.push_back(&results.occluded.at(i));
    else
      hits.push_back(&results.hits.at(i));
  }
  return type == RayType::ao ? ao_image(rays, occluded) : diffuse_hit_image(rays, hits);
}

SampledImages sampled_images(const RayTree& tree, const RayTreeResults& results) {
  return {sampled_image(tree, results, RayType::ao), sampled_image(tree, results, RayType::diffuse)};
}

}  // namespace oqbench
