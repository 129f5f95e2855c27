#pragma once
// One row of frames.csv: one frame x method x ray type.
#include "renderer/core/frame_stats.hpp"
#include "renderer/core/ray_type.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace oqbench {

struct FrameRow {
  std::string scene, method, ray_type;
  int bounce =
      0;  // level of the hits the rays start from (0: camera rays and their shadow, reflection, refraction rays)
  int frame = 0, width = 0, height = 0;
  std::uint64_t rays = 0;  // active rays cast
  std::uint64_t hits = 0;  // closest-hit rays that hit / shadow rays occluded
  double cast_ms = 0.0;    // ray-casting time (method-measured, else wall)
  double wall_ms = 0.0;    // CPU wall time around the whole call
  double build_ms = 0.0;   // the method's acceleration-structure build (once per run)
  std::string clock;
  std::string note;  // why a row has no rays (a ray type the scene cannot produce)
  std::optional<double> hit_agreement, triangle_agreement, shadow_agreement, rmse, psnr_db;
  // Frame rows (the OQ method's frame path): its lit/shadowed decisions against truth cast from
  // the frame's own GPU-built shadow rays (does the pairing cast right?), and against truth's lit
  // decisions from its exact primary hits (what building the rays on the GPU costs).
  std::optional<double> frame_shadow_agreement, frame_shadow_agreement_exact;
  // What went wrong (against truth): closest-hit rows' wrong hits and relative hit-distance
  // errors (evaluation/metrics.hpp HitErrors); shadow rows' (and frame rows', on the frame's own shadow
  // rays) false occlusion and false light, fractions of the active rays (ShadowErrors).
  std::optional<std::uint64_t> wrong_hits;
  std::optional<double> t_rel_err_max, t_rel_err_mean, false_occlusion, false_light;
  // Against the run's reference (RunConfig: truth on the exact, full-resolution, deep rays): the
  // method's image (reconstructed to the full resolution) and, for bounce-0 shadow rows and frame
  // rows, its per-pixel lit decisions (fractions of the reference's surface pixels).
  std::optional<double> psnr_ref_db, ref_false_occlusion, ref_false_light;
  FrameStats stats;

  double mrays_s() const { return cast_ms > 0.0 ? double(rays) / (cast_ms * 1e3) : 0.0; }
  // The agreement that fits the row's ray type: occlusion for any-hit rays (shadow, ao), hits for
  // the others.
  std::optional<double> agreement() const {
    const std::optional<RayType> type = ray_type_from_name(ray_type);
    return type && is_any_hit(*type) ? shadow_agreement : hit_agreement;
  }
};

}  // namespace oqbench
