#include "bench/csv_schema.hpp"

namespace oqbench {

const std::vector<std::string>& pass_names() {
  static const std::vector<std::string> names = {"gbuffer",   "shading",        "ray_init", "upload",
                                                 "merge",     "render_visible", "query",    "render_new",
                                                 "composite", "query_wait",     "readback"};
  return names;
}

const std::vector<std::string>& counter_names() {
  static const std::vector<std::string> names = {
      "queries",   "queries_visible", "qph_pairs",      "qph_leaves",     "pairs_rendered", "pairs_skipped",
      "box_tests", "tri_tests",       "nodes_visited",  "pairs_culled",   "splits",         "merges",
      "requeries", "merges_held",     "leaves_demoted", "queries_certain"};
  return names;
}

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"scene",
                                  "method",
                                  "ray_type",
                                  "bounce",
                                  "frame",
                                  "width",
                                  "height",
                                  "rays",
                                  "hits",
                                  "cast_ms",
                                  "wall_ms",
                                  "mrays_s",
                                  "clock",
                                  "build_ms",
                                  "hit_agreement",
                                  "triangle_agreement",
                                  "shadow_agreement",
                                  "rmse",
                                  "psnr_db",
                                  "frame_shadow_agreement",
                                  "frame_shadow_agreement_exact",
                                  "wrong_hits",
                                  "t_rel_err_max",
                                  "t_rel_err_mean",
                                  "false_occlusion",
                                  "false_light",
                                  "psnr_ref_db",
                                  "ref_false_occlusion",
                                  "ref_false_light"};
    for (const auto& p : pass_names()) c.push_back("pass_" + p + "_ms");
    for (const auto& n : counter_names()) c.push_back(n);
    c.push_back("box_tests_per_ray");
    c.push_back("tri_tests_per_ray");
    c.push_back("gpu_peak_bytes");
    c.push_back("note");
    return c;
  }();
  return cols;
}

}  // namespace oqbench
