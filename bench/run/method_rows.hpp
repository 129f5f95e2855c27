#pragma once
// One method's rows of a frame: a row per ray set it casts (timed; the ao and diffuse sets one row
// per type, summed over their samples), zero rows for the ray types
// asked for that the scene cannot produce, its Whitted image from its own answers scored against
// truth's, and its own whole frame (run.frame_path; only a FrameRenderer has one). Images into
// images/ when the frame is one of run.image_frames.
#include "bench/frame_row.hpp"
#include "bench/progress.hpp"
#include "bench/run/ground_truth.hpp"
#include "bench/run/image_files.hpp"
#include "bench/run/row_scoring.hpp"
#include "bench/run/run_methods.hpp"
#include "bench/run/run_setup.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/whitted/ray_tree.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace oqbench {

// The images of the sampled ray types (with run.images), by type.
inline constexpr std::pair<RayType, ImageKind> kSampledImages[] = {{RayType::ao, ImageKind::ao},
                                                                   {RayType::diffuse, ImageKind::diffuse}};

// What every method's rows of one frame share.
struct FrameInput {
  int frame = 0;
  const PinholeCamera& camera;
  const RayTree& tree;              // the shared rays of the frame
  const RayTreeResults& setup_res;  // the setup tracer's answers on them
  bool write_images = false;
};

class MethodRows {
 public:
  // `truth`: null without validation (no scores). All must outlive this.
  MethodRows(const RunSetup& setup, const WhittedTracer& tracer, const GroundTruth* truth, const ImageFiles& images,
             Progress& progress);

  std::vector<FrameRow> rows(MethodState& m, const FrameInput& in) const;

 private:
  void cast_ray_sets(MethodState& m, const FrameInput& in, RayTreeResults& res, std::vector<FrameRow>& rows) const;
  FrameRow sampled_row(MethodState& m, const FrameInput& in, RayTreeResults& res, RayType type) const;
  void add_zero_rows(const MethodState& m, int frame, std::vector<FrameRow>& rows) const;
  void whitted_image(const MethodState& m, const FrameInput& in, const RayTreeResults& res,
                     std::vector<FrameRow>& rows) const;
  std::optional<FrameRow> frame_row(MethodState& m, const FrameInput& in) const;
  FrameRow new_row(const MethodState& m, const std::string& type, int bounce, int frame) const;

  const RunSetup& setup_;
  const WhittedTracer& tracer_;
  const GroundTruth* truth_;
  std::optional<RowScorer> scorer_;  // with truth
  const ImageFiles& images_;
  Progress& progress_;
};

}  // namespace oqbench
