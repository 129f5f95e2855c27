#pragma once
// One row of frames.csv: one frame x method x ray type.
#include "renderer/core/frame_stats.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace oq {

struct FrameRow {
  std::string scene, method, ray_type;
  int bounce = 0;  // level of the hits the rays start from (0: camera rays and their shadow, reflection, refraction rays)
  int frame = 0, width = 0, height = 0;
  std::uint64_t rays = 0;   // active rays cast
  std::uint64_t hits = 0;   // closest-hit rays that hit / shadow rays occluded
  double cast_ms = 0.0;     // ray-casting time (method-measured, else wall)
  double wall_ms = 0.0;     // CPU wall time around the whole call
  double build_ms = 0.0;    // the method's acceleration-structure build (once per run)
  std::string clock;
  std::string note;  // why a row has no rays (a ray type the scene cannot produce)
  std::optional<double> hit_agreement, triangle_agreement, shadow_agreement, rmse, psnr_db;
  FrameStats stats;

  double mrays_s() const { return cast_ms > 0.0 ? double(rays) / (cast_ms * 1e3) : 0.0; }
};

}  // namespace oq
