#pragma once
// The accuracy of the OQ method's frame path (render_frame) beyond its image: its per-pixel
// lit/shadowed decisions against the ground truth's (the frame rows' frame_shadow_agreement and
// frame_shadow_agreement_exact columns).
#include "evaluation/metrics.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_caster.hpp"

#include <cstdint>
#include <span>

namespace oqbench {

struct FrameShadowAgreement {
  // The frame's active GPU-built shadow rays (bounce 0) whose occlusion `truth` confirms when it
  // casts the same rays: does the pairing cast right.
  double own_rays = 1.0;
  // Its lit decisions against truth's from the exact primary hits (lit_agreement): what building
  // the rays on the GPU costs.
  double exact = 1.0;
  // The frame's own shadow rays against truth's occlusion of them: acne and leaks.
  ShadowErrors errors;
};

// `truth_lit`: truth's lit decisions (lit_pixels of make_shadow_rays' rays from `truth_primary`).
FrameShadowAgreement frame_shadow_agreement(const FrameRenderer& frame, RayCaster& truth,
                                            std::span<const std::uint8_t> truth_lit,
                                            std::span<const Hit> truth_primary);

}  // namespace oqbench
