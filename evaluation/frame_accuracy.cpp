#include "evaluation/frame_accuracy.hpp"

#include "evaluation/metrics.hpp"

#include <vector>

namespace oqbench {

FrameShadowAgreement frame_shadow_agreement(const FrameRenderer& frame, RayCaster& truth,
                                            std::span<const std::uint8_t> truth_lit,
                                            std::span<const Hit> truth_primary) {
  const RayImage rays = frame.frame_shadow_rays();
  const std::vector<std::uint8_t> occluded = frame.frame_shadow_occluded();
  std::vector<std::uint8_t> truth_occluded(rays.rays.size(), 0);
  FrameStats ignored;
  truth.trace_occluded(RaySet{RayType::shadow, 0}, rays, truth_occluded, ignored);
  FrameShadowAgreement a;
  a.own_rays = shadow_agreement(rays, occluded, truth_occluded);
  a.errors = shadow_errors(rays, occluded, truth_occluded);
  a.exact = lit_agreement(rays, occluded, truth_lit, truth_primary);
  return a;
}

}  // namespace oqbench
