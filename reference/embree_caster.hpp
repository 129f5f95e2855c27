#pragma once
// The Embree 3 tracers: "embree-single" (rtcIntersect1 / rtcOccluded1) and "embree-packet4/8/16"
// (rtcIntersect4/8/16 / rtcOccluded4/8/16 over 2x2 / 4x2 / 4x4 pixel blocks, lanes of pixels
// outside the image or with inactive rays masked off). Work is split over 16x16-pixel tiles with
// TBB, every task with FTZ/DAZ (ftz_daz.hpp). Primary rays are generated on the fly from
// PinholeCamera::direction and traced with RTC_INTERSECT_CONTEXT_FLAG_COHERENT. Embree has no
// per-ray work counters, so these methods report none.
//
// robust (the default) sets RTC_SCENE_FLAG_ROBUST: Embree's conservative traversal and
// intersection, without which it misses rays that run inside a box face and meet the next
// face's edge (tests/reference/axis_parallel_test.cpp). It costs up to ~30% of the ray rate,
// depending on scene and ray type (readme-reference.md); robust = false gives Embree's default
// mode.
#include "reference/embree_scene.hpp"
#include "renderer/core/ray_caster.hpp"

#include <string>

namespace oqbench {

class EmbreeCaster final : public RayCaster {
 public:
  // packet_width: 1, 4, 8 or 16 (std::invalid_argument otherwise). isa: the Embree device's ISA
  // (embree_device.hpp: "auto" or a name; InputError for an unknown one or one this CPU lacks).
  explicit EmbreeCaster(int packet_width, bool robust = true, std::string isa = "auto");

  std::string name() const override;
  void build(const Scene& scene) override;
  // embree_build_ms, embree_triangles, embree_degenerate_triangles, embree_packet_width,
  // embree_robust (1 or 0), embree_packet_native (1: the device has kernels of this width; 0:
  // Embree emulates it) and embree_kernel_width (the width its kernels run: 16 on AVX2 is 8).
  std::map<std::string, double> build_info() const override;
  // embree_isa (as asked), embree_isa_used ("auto" resolved for this CPU), embree_packets
  // ("16-wide packets, emulated as 2 x 8-wide").
  std::map<std::string, std::string> description() const override;

  void trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) override;
  void trace_closest(RaySet set, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) override;
  void trace_occluded(RaySet set, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) override;

 private:
  int packet_width_;
  bool robust_;
  std::string isa_;
  RTCDevice device_ = nullptr;
  EmbreeScene scene_;
  double build_ms_ = 0.0;
};

}  // namespace oqbench
