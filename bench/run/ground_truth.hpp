#pragma once
// The ground truth of a run's current camera pose: truth's answers on every set of the frame's
// shared rays, its Whitted image, its direct light with shadows (what the OQ method's frame path
// renders) and its lit decisions, reused while the camera does not move (same rays). And the run's
// reference, what every approximation is measured against: truth on its own exact, deep,
// full-resolution rays when the run's differ (RunSetup::reference), else truth itself.
#include "bench/run/run_setup.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/whitted/ray_tree.hpp"
#include "renderer/whitted/sampled_sets.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <cstdint>
#include <vector>

namespace oqbench {

struct TruthFrame {
  RayTreeResults res;             // truth's answers on every set of the frame's rays
  RgbImage image;                 // its Whitted image
  RgbImage direct;                // direct light with shadows only (with the frame path, or shadow rays)
  std::vector<std::uint8_t> lit;  // its direct-light decisions per pixel (with direct)
  std::vector<Hit> primary;       // its primary hits
  SampledImages sampled;          // its AO and diffuse-hit images (empty without those rays)
  bool valid = false;
  CameraPose pose;
};

class GroundTruth {
 public:
  // `truth`: the validating caster. `tracer`: the run's; `reference_tracer`: the reference's, null
  // when the reference is truth on the run's rays. Both must outlive this, as must `setup`.
  GroundTruth(RayCaster& truth, const RunSetup& setup, const WhittedTracer& tracer,
              const WhittedTracer* reference_tracer);

  // Truth (and the reference) for the frame of `camera` whose shared rays are `tree`; nothing
  // new while the pose is the last one's.
  void update(const PinholeCamera& camera, const RayTree& tree);

  RayCaster& caster() const { return *truth_; }
  const TruthFrame& truth() const { return truth_frame_; }
  bool separate_reference() const { return reference_tracer_ != nullptr; }
  const TruthFrame& reference() const { return separate_reference() ? reference_frame_ : truth_frame_; }

 private:
  // Truth's images and lit decisions from its answers `t.res` on `tree` (shaded by `tracer`).
  void shade(TruthFrame& t, const WhittedTracer& tracer, const PinholeCamera& camera, const RayTree& tree);

  RayCaster* truth_;
  const RunSetup& setup_;
  const WhittedTracer& tracer_;
  const WhittedTracer* reference_tracer_;
  TruthFrame truth_frame_, reference_frame_;
};

}  // namespace oqbench
