#pragma once
// A method's rows of a frame scored against the ground truth on the same rays (agreements, what
// went wrong, the image error its ray type causes) and against the run's reference (its image
// reconstructed to the full resolution, its per-pixel lit decisions).
#include "bench/frame_row.hpp"
#include "bench/run/ground_truth.hpp"
#include "bench/run/run_setup.hpp"
#include "evaluation/metrics.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/whitted/ray_tree.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace oqbench {

class RowScorer {
 public:
  // All must outlive the scorer.
  RowScorer(const GroundTruth& truth, const RunSetup& setup, const WhittedTracer& tracer);

  // The row of ray set `set` of `tree`, which the method answered with `res`: closest-hit rows
  // their hit and triangle agreement and hit errors, shadow rows their agreement and false
  // occlusion / light (bounce 0 also against the reference's lit decisions).
  void score_set(FrameRow& row, const RayTree& tree, std::size_t set, const RayTreeResults& res) const;
  // The row of the ao or diffuse sets `sets` (every sample of one type): as score_set over all
  // their rays together (ao rows as shadow rows, diffuse rows as closest-hit rows).
  void score_sampled(FrameRow& row, const RayTree& tree, std::span<const std::size_t> sets,
                     const RayTreeResults& res) const;
  // Every row of the method (`image`: its Whitted image from `res`): rmse / psnr_db of the image
  // with its answers for the row's ray type and truth's for the rest, against truth's;
  // psnr_ref_db of `image` against the reference's. An ao or diffuse row instead: its AO or
  // diffuse-hit image of `sampled` (renderer/whitted/sampled_sets.hpp, from `res`) against truth's
  // and the reference's.
  void score_image(std::vector<FrameRow>& rows, const RayTree& tree, const RayTreeResults& res, const RgbImage& image,
                   const SampledImages& sampled) const;
  // The frame row of `frame` (its last frame `image`, of the frame whose primary rays are `tree`'s):
  // against truth's direct light and lit decisions, and the reference's.
  void score_frame(FrameRow& row, const FrameRenderer& frame, const RgbImage& image, const RayTree& tree) const;

 private:
  // An image of the cast resolution against the reference's (full resolution).
  double psnr_against_reference(const RgbImage& image, const RgbImage& reference_image) const;
  // Lit decisions of the cast resolution against the reference's.
  ShadowErrors lit_against_reference(std::span<const std::uint8_t> lit) const;

  const GroundTruth& truth_;
  const RunSetup& setup_;
  const WhittedTracer& tracer_;
};

}  // namespace oqbench
