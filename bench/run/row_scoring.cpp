#include "bench/run/row_scoring.hpp"

#include "bench/image_output.hpp"
#include "evaluation/frame_accuracy.hpp"
#include "evaluation/metrics.hpp"
#include "renderer/core/ray_type.hpp"

#include <algorithm>

#include <map>
#include <string>

namespace oqbench {

RowScorer::RowScorer(const GroundTruth& truth, const RunSetup& setup, const WhittedTracer& tracer)
    : truth_(truth), setup_(setup), tracer_(tracer) {}

double RowScorer::psnr_against_reference(const RgbImage& image, const RgbImage& reference_image) const {
  return psnr_db(
      rmse(resample_image(image, setup_.full.width, setup_.full.height, setup_.reconstruction), reference_image));
}

ShadowErrors RowScorer::lit_against_reference(std::span<const std::uint8_t> lit) const {
  const TruthFrame& r = truth_.reference();
  return lit_errors(lit, setup_.cast.width, setup_.cast.height, r.lit, r.primary, setup_.full.width,
                    setup_.full.height);
}

void RowScorer::score_set(FrameRow& row, const RayTree& tree, std::size_t i, const RayTreeResults& res) const {
  const RayTreeSet& set = tree.sets[i];
  const RayTreeResults& truth = truth_.truth().res;
  if (set.occlusion()) {
    row.shadow_agreement = set_agreement(tree, i, res, truth);
    const ShadowErrors e = shadow_errors(set.rays, res.occluded[i], truth.occluded[i]);
    row.false_occlusion = e.false_occlusion;
    row.false_light = e.false_light;
    if (set.bounce == 0) {  // the primary surface's shadow rays: its lit decisions per pixel
      const ShadowErrors r = lit_against_reference(lit_pixels(set.rays, res.occluded[i]));
      row.ref_false_occlusion = r.false_occlusion;
      row.ref_false_light = r.false_light;
    }
  } else {
    row.hit_agreement = hit_agreement(res.hits[i], truth.hits[i], set.rays, set.camera);
    row.triangle_agreement = triangle_agreement(res.hits[i], truth.hits[i], set.rays, set.camera);
    const HitErrors e = hit_errors(res.hits[i], truth.hits[i], set.rays, set.camera);
    row.wrong_hits = e.wrong_hits;
    row.t_rel_err_max = e.t_rel_err_max;
    row.t_rel_err_mean = e.t_rel_err_mean;
  }
}

void RowScorer::score_sampled(FrameRow& row, const RayTree& tree, std::span<const std::size_t> sets,
                              const RayTreeResults& res) const {
  const RayTreeResults& truth = truth_.truth().res;
  double active = 0, agree = 0, occlusion = 0, light = 0, hit = 0, triangle = 0, t_sum = 0, both = 0, t_max = 0;
  std::uint64_t wrong = 0;
  for (std::size_t i : sets) {
    const RayTreeSet& set = tree.sets[i];
    const double n = double(set.active);
    active += n;
    if (set.occlusion()) {
      agree += n * set_agreement(tree, i, res, truth);
      const ShadowErrors e = shadow_errors(set.rays, res.occluded[i], truth.occluded[i]);
      occlusion += n * e.false_occlusion;
      light += n * e.false_light;
    } else {
      hit += n * hit_agreement(res.hits[i], truth.hits[i], set.rays, false);
      triangle += n * triangle_agreement(res.hits[i], truth.hits[i], set.rays, false);
      const HitErrors e = hit_errors(res.hits[i], truth.hits[i], set.rays, false);
      wrong += e.wrong_hits;
      t_max = std::max(t_max, e.t_rel_err_max);
      t_sum += double(e.both_hit) * e.t_rel_err_mean;
      both += double(e.both_hit);
    }
  }
  const auto mean = [&](double sum) { return active > 0 ? sum / active : 1.0; };
  if (is_any_hit(tree.sets[sets.front()].type)) {
    row.shadow_agreement = mean(agree);
    row.false_occlusion = active > 0 ? occlusion / active : 0.0;
    row.false_light = active > 0 ? light / active : 0.0;
  } else {
    row.hit_agreement = mean(hit);
    row.triangle_agreement = mean(triangle);
    row.wrong_hits = wrong;
    row.t_rel_err_max = t_max;
    row.t_rel_err_mean = both > 0 ? t_sum / both : 0.0;
  }
}

void RowScorer::score_image(std::vector<FrameRow>& rows, const RayTree& tree, const RayTreeResults& res,
                            const RgbImage& image, const SampledImages& sampled) const {
  const TruthFrame& truth = truth_.truth();
  // A row's rmse / psnr_db: the image with the method's answers for that ray type (every bounce)
  // and truth's for every other set, against truth's: the error its own rays cause.
  std::map<std::string, double> by_type;
  for (const auto& r : rows) {
    if (r.clock == "none" || by_type.contains(r.ray_type)) continue;
    if (const std::optional<RayType> type = ray_type_from_name(r.ray_type); type && is_sampled(*type)) {
      by_type[r.ray_type] = rmse(sampled.of(*type), truth.sampled.of(*type));
      continue;
    }
    RayTreeResults mixed = truth.res;
    for (std::size_t i = 0; i < tree.sets.size(); ++i)
      if (ray_type_name(tree.sets[i].type) == r.ray_type) {
        mixed.hits[i] = res.hits[i];
        mixed.occluded[i] = res.occluded[i];
      }
    by_type[r.ray_type] = rmse(tracer_.composite(tree, mixed), truth.image);
  }
  // psnr_ref_db: the method's whole image (all its answers) against the reference; of an ao or
  // diffuse row, its AO or diffuse-hit image against the reference's.
  const TruthFrame& reference = truth_.reference();
  const double ref = psnr_against_reference(image, reference.image);
  for (auto& r : rows) {
    if (const auto it = by_type.find(r.ray_type); it != by_type.end()) {
      r.rmse = it->second;
      r.psnr_db = psnr_db(it->second);
    }
    const std::optional<RayType> type = ray_type_from_name(r.ray_type);
    if (type && is_sampled(*type) && r.clock != "none")
      r.psnr_ref_db = psnr_against_reference(sampled.of(*type), reference.sampled.of(*type));
    else
      r.psnr_ref_db = ref;
  }
}

void RowScorer::score_frame(FrameRow& row, const FrameRenderer& frame, const RgbImage& image,
                            const RayTree& tree) const {
  const TruthFrame& truth = truth_.truth();
  row.rmse = rmse(image, truth.direct);
  row.psnr_db = psnr_db(*row.rmse);
  const std::optional<std::size_t> primary_set = tree.find(RayType::primary, 0);
  const FrameShadowAgreement a =
      frame_shadow_agreement(frame, truth_.caster(), truth.lit, truth.res.hits[*primary_set]);
  row.frame_shadow_agreement = a.own_rays;
  row.frame_shadow_agreement_exact = a.exact;
  row.false_occlusion = a.errors.false_occlusion;
  row.false_light = a.errors.false_light;
  row.psnr_ref_db = psnr_against_reference(image, truth_.reference().direct);
  const ShadowErrors r = lit_against_reference(lit_pixels(frame.frame_shadow_rays(), frame.frame_shadow_occluded()));
  row.ref_false_occlusion = r.false_occlusion;
  row.ref_false_light = r.false_light;
}

}  // namespace oqbench
