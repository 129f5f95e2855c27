#pragma once
// The config tables of the OQ method:
//   [oq] max_leaf_triangles = 16, bvh_bins = 32, sph_depth = 4, min_patch_pixels = 0,
//        split = "relative_area" | "first_sph", temporal_coherence = true,
//        requery_probability = 0.1, query_batch = 64, seed = 1, gpu_counters = true,
//        frame_reflections = 0 (mirror bounces of the frame path, run.frame_path; 0..16)
//   [gl] backend = "auto" | "egl" | "egl-device" | "osmesa", device = 0, debug = false
// Unknown keys and out-of-range values are InputErrors naming file, line and key.
#include "bench/config_table.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/oq/oq_params.hpp"

#include <memory>

namespace oqbench {

// Either table may be null (defaults). Calls finish() on both.
oq::OqParams parse_oq_config(ConfigTable* oq_table, ConfigTable* gl);

// The method "oq" (creates its GL context; throws std::runtime_error naming every backend tried
// when there is none).
std::unique_ptr<RayCaster> make_oq_method(const oq::OqParams& params);

}  // namespace oqbench
