#include "bench/run/method_rows.hpp"

#include "bench/image_output.hpp"
#include "bench/slowdown.hpp"
#include "evaluation/error_image.hpp"
#include "evaluation/side_by_side.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/core/ray_type.hpp"
#include "renderer/core/stopwatch.hpp"
#include "renderer/whitted/sampled_sets.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace oqbench {

namespace {
// A row's cast_ms: the method's own measurement of its casting (FrameStats::cast_ms: the pairing
// steps of the OQ method, its whole frame for a frame row, a CPU tracer's cast), else the wall time.
double cast_ms_of(const FrameRow& row) { return row.stats.cast_ms >= 0.0 ? row.stats.cast_ms : row.wall_ms; }

// OQBENCH_SLOWDOWN (bench/slowdown.hpp): the known delay of the timing verdicts' test, a fraction
// of the set's own cast time added to it (and to the wall time).
void slow_down(const std::string& method, FrameRow& row) {
  const double f = slowdown_fraction(method);
  if (f <= 0.0) return;
  const double waited = busy_wait_ms(f * cast_ms_of(row));
  row.wall_ms += waited;
  if (row.stats.cast_ms >= 0.0) row.stats.cast_ms += waited;
}
// `to` += `from`: one sample's set added to its type's row.
void add_stats(FrameStats& to, const FrameStats& from) {
  if (from.cast_ms >= 0.0) to.cast_ms = std::max(to.cast_ms, 0.0) + from.cast_ms;
  to.clock = from.clock;
  for (const auto& [pass, ms] : from.pass_ms) to.pass_ms[pass] += ms;
  for (const auto& [counter, n] : from.counters) to.counters[counter] += n;
  to.gpu_peak_bytes = std::max(to.gpu_peak_bytes, from.gpu_peak_bytes);
}
}  // namespace

MethodRows::MethodRows(const RunSetup& setup, const WhittedTracer& tracer, const GroundTruth* truth,
                       const ImageFiles& images, Progress& progress)
    : setup_(setup), tracer_(tracer), truth_(truth), images_(images), progress_(progress) {
  if (truth_) scorer_.emplace(*truth_, setup_, tracer_);
}

std::vector<FrameRow> MethodRows::rows(MethodState& m, const FrameInput& in) const {
  RayTreeResults res;
  res.resize_for(in.tree);
  std::vector<FrameRow> rows;
  cast_ray_sets(m, in, res, rows);
  add_zero_rows(m, in.frame, rows);
  if (truth_ || in.write_images) whitted_image(m, in, res, rows);
  if (setup_.frame_path)
    if (std::optional<FrameRow> row = frame_row(m, in)) rows.push_back(std::move(*row));
  return rows;
}

void MethodRows::cast_ray_sets(MethodState& m, const FrameInput& in, RayTreeResults& res,
                               std::vector<FrameRow>& rows) const {
  const RayTree& tree = in.tree;
  for (std::size_t i = 0; i < tree.sets.size(); ++i) {
    const RayTreeSet& set = tree.sets[i];
    if (set.sampled()) continue;  // one row per type below
    if (!setup_.plan.at(set.type).run) {
      // Not benchmarked in this run (e.g. primary rays of a shadow-only run): the shared answers
      // stand in, so the image shows only what the method did cast.
      res.hits[i] = in.setup_res.hits[i];
      res.occluded[i] = in.setup_res.occluded[i];
      continue;
    }
    const std::string type(ray_type_name(set.type));
    progress_.update(in.frame, fmt::format("frame {} {} {} {}", in.frame, m.name, type, set.bounce));
    FrameRow row = new_row(m, type, set.bounce, in.frame);
    const Stopwatch t0;
    trace_set(*m.caster, in.camera, tree, i, res, row.stats);
    row.wall_ms = t0.ms();
    slow_down(m.name, row);
    row.rays = set.camera ? tree.pixels() : set.active;
    row.hits = set_hits(tree, i, res);
    if (scorer_) scorer_->score_set(row, tree, i, res);
    row.cast_ms = cast_ms_of(row);
    row.clock = row.stats.clock;
    rows.push_back(std::move(row));
  }
  for (RayType type : {RayType::ao, RayType::diffuse})
    if (setup_.plan.runs(type)) rows.push_back(sampled_row(m, in, res, type));
}

// The ao or diffuse row: every sample's set cast (one call each, as a bounce of reflection rays is),
// the times, counters, rays and hits summed over the samples.
FrameRow MethodRows::sampled_row(MethodState& m, const FrameInput& in, RayTreeResults& res, RayType type) const {
  const RayTree& tree = in.tree;
  const std::string name(ray_type_name(type));
  const std::vector<std::size_t> sets = sampled_sets(tree, type);
  FrameRow row = new_row(m, name, 0, in.frame);
  for (std::size_t i : sets) {
    progress_.update(in.frame, fmt::format("frame {} {} {} sample {}", in.frame, m.name, name, tree.sets[i].sample));
    FrameStats stats;
    const Stopwatch t0;
    trace_set(*m.caster, in.camera, tree, i, res, stats);
    row.wall_ms += t0.ms();
    add_stats(row.stats, stats);
    row.rays += tree.sets[i].active;
    row.hits += set_hits(tree, i, res);
  }
  slow_down(m.name, row);
  if (scorer_ && !sets.empty()) scorer_->score_sampled(row, tree, sets, res);
  row.cast_ms = cast_ms_of(row);
  row.clock = row.stats.clock;
  return row;
}

// Ray types asked for that the scene cannot produce: rows with zero rays.
void MethodRows::add_zero_rows(const MethodState& m, int frame, std::vector<FrameRow>& rows) const {
  for (RayType t : kAllRayTypes)
    if (setup_.plan.zero_rows(t)) {
      FrameRow row = new_row(m, std::string(ray_type_name(t)), 0, frame);
      row.clock = "none";
      row.note = setup_.plan.at(t).reason;
      rows.push_back(std::move(row));
    }
}

// The method's Whitted image, from its own answers on the shared rays: its error against truth's
// goes into every row of the method, and the image into images/ when asked.
void MethodRows::whitted_image(const MethodState& m, const FrameInput& in, const RayTreeResults& res,
                               std::vector<FrameRow>& rows) const {
  const RgbImage img = tracer_.composite(in.tree, res);
  const SampledImages sampled = sampled_images(in.tree, res);
  if (scorer_) scorer_->score_image(rows, in.tree, res, img, sampled);
  if (!in.write_images) return;
  images_.write(img, m.name, ImageKind::whitted, in.frame);
  for (const auto& [type, kind] : kSampledImages)
    if (setup_.plan.runs(type)) images_.write(sampled.of(type), m.name, kind, in.frame);
  if (!truth_) return;
  const TruthFrame& truth = truth_->truth();
  images_.write(side_by_side(img, truth.image), m.name, ImageKind::vs_groundtruth, in.frame);
  images_.write(error_heat_map(wrong_rays_per_pixel(in.tree, res, truth.res), truth.image), m.name, ImageKind::errors,
                in.frame);
}

// The thesis's whole frame (only the OQ method has one: rasterized G-buffer, Phong, shadow rays
// initialised on the GPU and cast through the pairing, composite), compared with truth's direct
// light; nothing for a method without a frame renderer.
std::optional<FrameRow> MethodRows::frame_row(MethodState& m, const FrameInput& in) const {
  FrameRenderer* fr = m.caster->frame_renderer();
  if (!fr) return std::nullopt;
  progress_.update(in.frame, fmt::format("frame {} {} frame", in.frame, m.name));
  FrameRow row = new_row(m, "frame", 0, in.frame);
  const Stopwatch t0;
  const RgbImage img = fr->render_frame(in.camera, setup_.light, row.stats, tracer_.params());
  row.wall_ms = t0.ms();
  row.rays = in.tree.pixels();
  row.cast_ms = cast_ms_of(row);
  row.clock = row.stats.clock;
  if (scorer_) scorer_->score_frame(row, *fr, img, in.tree);
  if (in.write_images) {
    images_.write(img, m.name, ImageKind::frame, in.frame);
    if (truth_)
      images_.write(side_by_side(img, truth_->truth().direct), m.name, ImageKind::frame_vs_groundtruth_direct,
                    in.frame);
  }
  return row;
}

FrameRow MethodRows::new_row(const MethodState& m, const std::string& type, int bounce, int frame) const {
  FrameRow row;
  row.scene = setup_.scene.name;
  row.method = m.name;
  row.ray_type = type;
  row.bounce = bounce;
  row.frame = frame;
  row.width = setup_.cast.width;
  row.height = setup_.cast.height;
  row.build_ms = m.build_ms;
  return row;
}

}  // namespace oqbench
