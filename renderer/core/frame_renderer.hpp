#pragma once
// A method that renders the thesis's whole frame itself (the OQ method: rasterized G-buffer, Phong,
// shadow rays built on the GPU and cast through its pairing, composite). RayCaster::frame_renderer()
// says whether a method is one: the frame loop asks instead of casting to a concrete type.
#include "renderer/core/frame_stats.hpp"
#include "renderer/core/gbuffer_channel.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/core/rgb_image.hpp"
#include "renderer/core/shading_params.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace oqbench {

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // One frame of `camera` lit by the point `light`, shaded with `shading`; per-pass times and the
  // work counters into `stats`.
  virtual RgbImage render_frame(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats,
                                const ShadingParams& shading = {}) = 0;
  // The last frame's own bounce-0 shadow rays and its answers for them (1: occluded), so that they
  // can be checked against the ground truth.
  virtual RayImage frame_shadow_rays() const = 0;
  virtual std::vector<std::uint8_t> frame_shadow_occluded() const = 0;
  // The G-buffer channels the run's ray plan needs (renderer/plan/ray_plan.hpp), before the first
  // frame: a frame renderer allocates and fills only those it supports of them. Without a call it
  // models what the scene needs.
  virtual void plan_gbuffer(const std::vector<GBufferChannel>& channels) = 0;
};

}  // namespace oqbench
