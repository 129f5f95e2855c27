#include "bench/frame_loop.hpp"

#include "bench/camera_build.hpp"
#include "bench/config_table.hpp"
#include "bench/csv_writer.hpp"
#include "bench/error_image.hpp"
#include "bench/failpoint.hpp"
#include "bench/frame_accuracy.hpp"
#include "bench/image_output.hpp"
#include "bench/json_file.hpp"
#include "bench/memory_estimate.hpp"
#include "bench/method_registry.hpp"
#include "bench/metrics.hpp"
#include "bench/progress.hpp"
#include "bench/ray_plan_table.hpp"
#include "bench/run_metadata.hpp"
#include "bench/run_resume.hpp"
#include "bench/scene_source.hpp"
#include "bench/system_info.hpp"
#include "bench/whitted_config.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/contains.hpp"
#include "renderer/core/coordinate_range.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/core/stopwatch.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "renderer/whitted/whitted_render.hpp"
#include "renderer/whitted/whitted_tracer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <map>
#include <memory>

namespace oqbench {

namespace fs = std::filesystem;
namespace {

struct MethodState {
  std::string name;
  std::unique_ptr<RayCaster> caster;  // null for "truth" when it is the validator (see below)
  double build_ms = 0.0;
};

bool same_pose(const CameraPose& a, const CameraPose& b) {
  return a.position == b.position && a.forward == b.forward && a.up == b.up && a.fov_y_deg == b.fov_y_deg;
}

// A row's cast_ms: the method's own measurement of its casting (FrameStats::cast_ms: the pairing
// steps of the OQ method, its whole frame for a frame row, a CPU tracer's cast), else the wall time.
double cast_ms_of(const FrameRow& row) { return row.stats.cast_ms >= 0.0 ? row.stats.cast_ms : row.wall_ms; }

// Sums for the summary printed at the end.
struct Totals {
  std::uint64_t rays = 0;
  double cast_ms = 0.0;
  double min_agreement = 1.0;
  bool validated = false;
  int frames = 0;

  // One frame's row (its agreement: shadow_agreement of shadow rows, else hit_agreement).
  void add(std::uint64_t row_rays, double row_cast_ms, std::optional<double> agreement) {
    rays += row_rays;
    cast_ms += row_cast_ms;
    frames += 1;
    if (!agreement) return;
    validated = true;
    min_agreement = std::min(min_agreement, *agreement);
  }
};

// The ground truth of the current camera pose, reused while the camera does not move (same rays).
// The run's reference is one too, on its own rays (exact, full resolution, deep).
struct FrameTruth {
  RayTreeResults res;             // truth's answers on every set of the frame's rays
  RgbImage image;                 // its Whitted image
  RgbImage direct;                // direct light with shadows only (what the frame path renders)
  std::vector<std::uint8_t> lit;  // its direct-light decisions per pixel (frame rows)
  std::vector<Hit> primary;       // its primary hits
  bool valid = false;
  CameraPose pose;
};

// What every method's rows of one frame share.
struct FrameInput {
  int frame = 0;
  const PinholeCamera& camera;
  const RayTree& tree;              // the shared rays of the frame
  const RayTreeResults& setup_res;  // the setup tracer's answers on them
  bool write_images = false;
};

// One run, step by step (run()): check the methods, load the scene, plan the rays, open the output,
// build the methods, then frame by frame cast and compare, and finish run.json.
class BenchmarkRun {
 public:
  BenchmarkRun(const BenchConfig& config, const RunOptions& options) : config_(config), options_(options) {}
  RunResult run();

 private:
  // Before anything is written.
  void load_scene();
  void plan_rays();
  void check_memory();
  void open_output();
  // From here on a failure is recorded in run.json.
  void build_methods();
  void run_frames();
  // The run's method of that name (a reference caster) or, for "truth", the validating truth; else
  // one of its own, built, kept in `own`.
  RayCaster* method_or_own(const std::string& name, std::unique_ptr<RayCaster>& own);
  void finish();
  // run.json's memory: each method's (GPU bytes) and the process's peak RSS.
  void record_memory();
  void print_summary() const;

  // One frame.
  void run_frame(int frame);
  // A frame an earlier run wrote (resume): cast again, untimed and unwritten, by the methods that
  // keep state across frames, exactly as the first time.
  void replay_frame(int frame);
  void update_truth(const PinholeCamera& camera, const RayTree& tree);
  // Truth's images and lit decisions from its answers `res` on `tree` (shaded by `tracer`).
  void shade_truth(FrameTruth& t, const WhittedTracer& tracer, const PinholeCamera& camera, const RayTree& tree);
  // What every approximation is measured against: the reference (separate_reference_) or truth.
  const FrameTruth& reference() const { return separate_reference_ ? reference_frame_ : truth_frame_; }
  // Against the reference: an image of the cast resolution (psnr_ref_db), and lit decisions.
  double psnr_against_reference(const RgbImage& img, const RgbImage& reference_img) const;
  ShadowErrors lit_against_reference(std::span<const std::uint8_t> lit) const;
  std::vector<FrameRow> method_rows(MethodState& m, const FrameInput& in);
  void cast_ray_sets(MethodState& m, const FrameInput& in, RayTreeResults& res, std::vector<FrameRow>& rows);
  void add_zero_rows(const MethodState& m, int frame, std::vector<FrameRow>& rows) const;
  void compare_whitted_image(const MethodState& m, const FrameInput& in, const RayTreeResults& res,
                             std::vector<FrameRow>& rows);
  std::optional<FrameRow> render_frame_row(MethodState& m, const FrameInput& in);
  void write_truth_images(int frame) const;
  void add_to_totals(const std::string& method, const FrameRow& row);

  FrameRow new_row(const MethodState& m, const std::string& type, int bounce, int frame) const;
  void write_image_file(const RgbImage& img, const std::string& stem) const;

  const BenchConfig& config_;
  const RunOptions& options_;
  RunResult result_;
  Scene scene_;
  SceneStats stats_;
  glm::vec3 light_{0.f};
  std::unique_ptr<CameraPath> path_;
  int frames_ = 0;
  int width_ = 0, height_ = 0;            // the cast resolution (render.resolution_scale of the full one)
  int full_width_ = 0, full_height_ = 0;  // [render] width x height
  Reconstruction reconstruction_ = Reconstruction::Bilinear;
  bool want_frame_ = false;  // "frame" rows (the OQ method's whole frame)
  RayPlan plan_;
  std::optional<WhittedTracer> tracer_;
  // The reference's tracer, when it differs from the run's (an approximate [render] or [shading]
  // setting, a deep reference of a scene with reflection or refraction): exact offsets, full
  // resolution, run.reference_depth bounces, min_throughput 0, refraction at back faces too.
  bool separate_reference_ = false;
  MemoryEstimate memory_;
  std::optional<AvailableMemory> available_;
  std::optional<WhittedTracer> reference_tracer_;
  FrameTruth reference_frame_;
  std::optional<RunMetadata> meta_;
  std::optional<CsvWriter> csv_;
  std::vector<MethodState> methods_;
  // The ground truth used for validation: the "truth" method if it runs, else a private one.
  RayCaster* truth_ = nullptr;
  std::unique_ptr<RayCaster> own_truth_;
  // The frame's rays are derived from one set of hits (run.setup_tracer, by default an Embree
  // 16-wide packet tracer; untimed), so that every method casts exactly the same secondary rays.
  // It is the run's own method of that name when the run has one (its casts are stateless), so
  // that no second Embree BVH evicts the measured one from the caches between frames; else one of
  // its own.
  RayCaster* setup_ = nullptr;
  std::unique_ptr<RayCaster> own_setup_;
  std::optional<Progress> progress_;
  std::map<std::string, std::map<std::string, Totals>> totals_;  // method -> "type/bounce"
  FrameTruth truth_frame_;
  std::vector<long long> image_frames_;
};

RunResult BenchmarkRun::run() {
  load_scene();
  plan_rays();
  check_memory();
  open_output();
  // From here on a failure is recorded in run.json ("failed", with the error) before it propagates:
  // the frames already written stay, and a reader can tell a failed run from a running one.
  try {
    build_methods();
    run_frames();
    finish();
    if (!options_.quiet) print_summary();
  } catch (const std::exception& e) {
    meta_->set_failed(e.what(), result_.frames_done, frames_);
    write_json_file(meta_->document(), result_.out_dir / "run.json");
    throw;
  }
  return result_;
}

void BenchmarkRun::load_scene() {
  const Stopwatch t_load;
  scene_ = oqbench::load_scene(config_.scene, &stats_);
  const double load_ms = t_load.ms();
  light_ = scene_light(config_.scene, scene_);
  if (options_.quiet) return;
  fmt::print(
      "scene {}: {} triangles ({} degenerate), {} materials, bounds ({:.4g}, {:.4g}, {:.4g}) - ({:.4g}, {:.4g}, "
      "{:.4g}), loaded in {:.0f} ms\n",
      scene_.name, stats_.triangles, stats_.degenerate_triangles, stats_.materials, stats_.bounds.lo.x,
      stats_.bounds.lo.y, stats_.bounds.lo.z, stats_.bounds.hi.x, stats_.bounds.hi.y, stats_.bounds.hi.z, load_ms);
  for (const auto& w : scene_.warnings) fmt::print(stderr, "warning: {}\n", w);
}

// The camera path, and what the scene needs: materials for ray tracing, the ray plan, the Whitted
// tracer.
void BenchmarkRun::plan_rays() {
  check_light_range(light_, config_location(config_.file, config_.positions.get(), "scene.light"));
  path_ = make_camera_path(config_.camera, default_pose(config_.scene, scene_));
  frames_ = path_->frames();
  result_.frames_planned = frames_;
  full_width_ = config_.render.width;
  full_height_ = config_.render.height;
  const double s = config_.render.resolution_scale;
  width_ = std::max(1, int(std::lround(full_width_ * s)));
  height_ = std::max(1, int(std::lround(full_height_ * s)));
  reconstruction_ = config_.render.reconstruction == "nearest" ? Reconstruction::Nearest : Reconstruction::Bilinear;
  want_frame_ = config_.run.frame_path;

  check_shading_materials(config_.shading, scene_);
  const ShadingConfig& shading = config_.shading;
  const std::vector<OpticalProperties> optics = scene_optics(scene_, shading);
  plan_ = make_ray_plan(scene_, optics, light_, config_.run.ray_types, config_.run.ray_types_explicit,
                        config_.render.max_depth);
  for (const auto& w : plan_.warnings) fmt::print(stderr, "warning: {}\n", w);
  tracer_.emplace(scene_, optics, light_, whitted_params(plan_, shading, config_.render.ray_offset_scale));
  WhittedParams exact = tracer_->params();
  exact.ray_offset_scale = 1.f;
  exact.refract_exits = true;
  if (config_.run.deep_reference) {
    // What the scene's mirrors and glass produce at the reference's depth, whatever the run's
    // render.max_depth (at 0 the run casts no reflection or refraction, and its reference must
    // still show them, so that the loss is measured).
    const RayPlan deep = make_ray_plan(scene_, optics, light_, config_.run.ray_types, false,
                                       std::max(config_.render.max_depth, config_.run.reference_depth));
    exact.reflection = deep.runs(RayType::reflection);
    exact.refraction = deep.runs(RayType::refraction);
    if (exact.reflection || exact.refraction) {
      exact.max_depth = std::max(exact.max_depth, config_.run.reference_depth);
      exact.min_throughput = 0.f;
    }
  }
  const WhittedParams& run = tracer_->params();
  separate_reference_ = width_ != full_width_ || height_ != full_height_ ||
                        run.ray_offset_scale != exact.ray_offset_scale || run.max_depth != exact.max_depth ||
                        run.min_throughput != exact.min_throughput || run.refract_exits != exact.refract_exits ||
                        run.reflection != exact.reflection || run.refraction != exact.refraction;
  if (separate_reference_) reference_tracer_.emplace(scene_, optics, light_, exact);
}

// The memory estimate against what this process may use (bench/memory_estimate.hpp): a run that
// cannot fit is refused before it allocates its ray sets and BVHs or writes anything.
void BenchmarkRun::check_memory() {
  const std::size_t methods = config_.run.methods.size() + (config_.run.validate ? 1 : 0);
  memory_ = estimate_run_memory(scene_.triangle_count(), full_width_, full_height_, plan_, methods);
  available_ = available_memory();
  if (!config_.run.memory_check || !available_ || memory_.total_bytes <= available_->bytes) return;
  const auto gib = [](std::uint64_t b) { return double(b) / double(1ull << 30); };
  throw InputError(fmt::format(
      "{}: the run needs about {:.1f} GiB ({:.1f} GiB for {} triangles, {:.1f} GiB for {}x{} pixels with {} "
      "reflection/refraction levels), more than the {:.1f} GiB available ({}); lower render.width and "
      "render.height, scene.object_triangles, run.ray_types or render.max_depth, or set run.memory_check = false",
      config_location(config_.file, config_.positions.get(), "run"), gib(memory_.total_bytes), gib(memory_.scene_bytes),
      scene_.triangle_count(), gib(memory_.pixel_bytes), full_width_, full_height_, memory_.secondary_sets,
      gib(available_->bytes), available_->source));
}

// The output folder, run.json (status "running") and frames.csv; a resumed run checks that its
// config and scene are the previous run's, and keeps that run's frames.
void BenchmarkRun::open_output() {
  result_.out_dir = options_.out_dir.empty() ? default_out_dir(config_.name) : options_.out_dir;
  fs::create_directories(result_.out_dir);
  meta_.emplace(config_, scene_, stats_, light_, options_.command_line);
  meta_->set_ray_plan(ray_plan_table(plan_));
  meta_->set_memory_estimate(memory_, available_);
  meta_->set_invocation(options_.config_file, options_.overrides, options_.scenes_dir);
  const int kept = options_.resume_frames;
  if (kept > 0) {
    check_resume_matches(meta_->document(), options_.resume_previous, result_.out_dir / "run.json");
    for (const KeptRow& r : keep_frames(result_.out_dir / "frames.csv", kept))
      totals_[r.method][r.ray_type + "/" + std::to_string(r.bounce)].add(r.rays, r.cast_ms, r.agreement);
    meta_->add_resume(kept);
    result_.frames_done = result_.frames_resumed = kept;
  }
  meta_->set_status("running", kept, frames_);
  write_json_file(meta_->document(), result_.out_dir / "run.json");
  csv_.emplace(result_.out_dir / "frames.csv", kept > 0);
}

// Each method built once (timed), the validating truth and the setup tracer.
void BenchmarkRun::build_methods() {
  for (const auto& name : config_.run.methods) {
    MethodState m{name, make_method(name, config_), 0.0};
    const Stopwatch t0;
    m.caster->build(scene_);
    m.build_ms = t0.ms();
    if (FrameRenderer* fr = m.caster->frame_renderer()) fr->plan_gbuffer(plan_.gbuffer_channels);
    meta_->add_method(name, m.build_ms, m.caster->build_info(), m.caster->description());
    methods_.push_back(std::move(m));
  }
  if (config_.run.validate) truth_ = method_or_own("truth", own_truth_);
  setup_ = method_or_own(config_.run.setup_tracer, own_setup_);
  write_json_file(meta_->document(), result_.out_dir / "run.json");
}

RayCaster* BenchmarkRun::method_or_own(const std::string& name, std::unique_ptr<RayCaster>& own) {
  for (auto& m : methods_)
    if (m.name == name) return m.caster.get();
  if (name == "truth" && truth_) return truth_;  // the validating truth, built already
  own = make_reference_caster(name, config_.reference);
  own->build(scene_);
  return own.get();
}

void BenchmarkRun::run_frames() {
  progress_.emplace(frames_, options_.progress && stderr_is_terminal());
  for (long long f : config_.run.image_frames) image_frames_.push_back(f < 0 ? frames_ + f : f);
  for (int frame = 0; frame < frames_; ++frame) {
    if (options_.stop && options_.stop->load()) {
      result_.interrupted = true;
      break;
    }
    if (frame < options_.resume_frames) {
      replay_frame(frame);
      progress_->update(frame + 1, "");
      continue;
    }
    run_frame(frame);
    result_.frames_done = frame + 1;
    progress_->update(frame + 1, "");
    // frames_done stays current, so that a killed run says how far it got.
    meta_->set_status("running", result_.frames_done, frames_);
    record_memory();
    write_json_file(meta_->document(), result_.out_dir / "run.json");
  }
  progress_->finish();
}

void BenchmarkRun::run_frame(int frame) {
  failpoint("frame");
  const CameraPose pose = path_->at(frame);
  const PinholeCamera camera(pose, width_, height_);
  const bool write_images =
      config_.run.images && std::find(image_frames_.begin(), image_frames_.end(), frame) != image_frames_.end();
  // The shared rays of this frame: every (ray type, bounce) set the plan casts.
  RayTreeResults setup_res;
  const RayTree tree = trace_ray_tree(*setup_, *tracer_, camera, &setup_res);
  if (truth_ && !(truth_frame_.valid && same_pose(pose, truth_frame_.pose))) update_truth(camera, tree);

  const FrameInput in{frame, camera, tree, setup_res, write_images};
  std::vector<FrameRow> rows;
  for (auto& m : methods_)
    for (FrameRow& r : method_rows(m, in)) {
      add_to_totals(m.name, r);
      rows.push_back(std::move(r));
    }
  if (write_images && truth_) write_truth_images(frame);
  for (const auto& r : rows) csv_->write(r);
  csv_->flush();
}

void BenchmarkRun::replay_frame(int frame) {
  const PinholeCamera camera(path_->at(frame), width_, height_);
  RayTreeResults setup_res;
  const RayTree tree = trace_ray_tree(*setup_, *tracer_, camera, &setup_res);
  for (auto& m : methods_) {
    if (!m.caster->keeps_state()) continue;
    progress_->update(frame, fmt::format("frame {} {}: replaying", frame, m.name));
    RayTreeResults res;
    res.resize_for(tree);
    FrameStats ignored;
    for (std::size_t i = 0; i < tree.sets.size(); ++i)
      if (plan_.at(tree.sets[i].type).run) trace_set(*m.caster, camera, tree, i, res, ignored);
    if (want_frame_)
      if (FrameRenderer* fr = m.caster->frame_renderer()) fr->render_frame(camera, light_, ignored, tracer_->params());
  }
}

void BenchmarkRun::update_truth(const PinholeCamera& camera, const RayTree& tree) {
  truth_frame_.res = trace_tree(*truth_, camera, tree);
  shade_truth(truth_frame_, *tracer_, camera, tree);
  if (!separate_reference_) return;
  // The reference: truth builds and casts its own exact, deep rays at the full resolution.
  const PinholeCamera full(camera.pose(), full_width_, full_height_);
  const RayTree reference_tree = trace_ray_tree(*truth_, *reference_tracer_, full, &reference_frame_.res);
  shade_truth(reference_frame_, *reference_tracer_, full, reference_tree);
}

void BenchmarkRun::shade_truth(FrameTruth& t, const WhittedTracer& tracer, const PinholeCamera& camera,
                               const RayTree& tree) {
  t.image = tracer.composite(tree, t.res);
  const std::optional<std::size_t> primary_set = tree.find(RayType::primary, 0);
  t.primary = t.res.hits[*primary_set];
  // Direct light with shadows only (what the OQ method's frame path renders) and the lit decisions;
  // when the plan casts no shadow rays the ground truth casts its own, by the same rule.
  const std::optional<std::size_t> shadow0 = tree.find(RayType::shadow, 0);
  if (want_frame_ || shadow0) {
    RayImage own_shadows;
    std::vector<std::uint8_t> own_occluded;
    if (!shadow0) {
      own_shadows = make_shadow_rays(scene_, t.primary, camera.width(), camera.height(), camera.origin(), light_,
                                     tracer.params().ray_offset_scale);
      own_occluded.assign(own_shadows.rays.size(), 0);
      FrameStats ignored;
      truth_->trace_occluded(RaySet{RayType::shadow, 0}, own_shadows, own_occluded, ignored);
    }
    const RayImage& shadow_rays = shadow0 ? tree.sets[*shadow0].rays : own_shadows;
    const std::span<const std::uint8_t> occluded =
        shadow0 ? std::span<const std::uint8_t>(t.res.occluded[*shadow0]) : std::span<const std::uint8_t>(own_occluded);
    t.direct = shade_direct(scene_, camera, light_, t.primary, &shadow_rays, occluded, tracer.params());
    t.lit = lit_pixels(shadow_rays, occluded);
  }
  t.valid = true;
  t.pose = camera.pose();
}

double BenchmarkRun::psnr_against_reference(const RgbImage& img, const RgbImage& reference_img) const {
  return psnr_db(rmse(resample_image(img, full_width_, full_height_, reconstruction_), reference_img));
}

ShadowErrors BenchmarkRun::lit_against_reference(std::span<const std::uint8_t> lit) const {
  const FrameTruth& r = reference();
  return lit_errors(lit, width_, height_, r.lit, r.primary, full_width_, full_height_);
}

// One method's rows of a frame: a row per ray set it casts, zero rows for ray types the scene
// cannot produce, its Whitted image compared with truth's, and its own frame.
std::vector<FrameRow> BenchmarkRun::method_rows(MethodState& m, const FrameInput& in) {
  RayTreeResults res;
  res.resize_for(in.tree);
  std::vector<FrameRow> rows;
  cast_ray_sets(m, in, res, rows);
  add_zero_rows(m, in.frame, rows);
  if (truth_ || in.write_images) compare_whitted_image(m, in, res, rows);
  if (want_frame_)
    if (std::optional<FrameRow> row = render_frame_row(m, in)) rows.push_back(std::move(*row));
  return rows;
}

void BenchmarkRun::cast_ray_sets(MethodState& m, const FrameInput& in, RayTreeResults& res,
                                 std::vector<FrameRow>& rows) {
  const RayTree& tree = in.tree;
  for (std::size_t i = 0; i < tree.sets.size(); ++i) {
    const RayTreeSet& set = tree.sets[i];
    if (!plan_.at(set.type).run) {
      // Not benchmarked in this run (e.g. primary rays of a shadow-only run): the shared answers
      // stand in, so the image shows only what the method did cast.
      res.hits[i] = in.setup_res.hits[i];
      res.occluded[i] = in.setup_res.occluded[i];
      continue;
    }
    const std::string type(ray_type_name(set.type));
    progress_->update(in.frame, fmt::format("frame {} {} {} {}", in.frame, m.name, type, set.bounce));
    FrameRow row = new_row(m, type, set.bounce, in.frame);
    const Stopwatch t0;
    trace_set(*m.caster, in.camera, tree, i, res, row.stats);
    row.wall_ms = t0.ms();
    row.rays = set.camera ? tree.pixels() : set.active;
    row.hits = set_hits(tree, i, res);
    if (truth_) {
      const RayTreeResults& truth = truth_frame_.res;
      if (set.occlusion()) {
        row.shadow_agreement = set_agreement(tree, i, res, truth);
        const ShadowErrors e = shadow_errors(set.rays, res.occluded[i], truth.occluded[i]);
        row.false_occlusion = e.false_occlusion;
        row.false_light = e.false_light;
        if (set.bounce == 0) {  // the primary surface's shadow rays: its lit decisions per pixel
          const ShadowErrors r = lit_against_reference(lit_pixels(set.rays, res.occluded[i]));
          row.ref_false_occlusion = r.false_occlusion;
          row.ref_false_light = r.false_light;
        }
      } else {
        row.hit_agreement = hit_agreement(res.hits[i], truth.hits[i], set.rays, set.camera);
        row.triangle_agreement = triangle_agreement(res.hits[i], truth.hits[i], set.rays, set.camera);
        const HitErrors e = hit_errors(res.hits[i], truth.hits[i], set.rays, set.camera);
        row.wrong_hits = e.wrong_hits;
        row.t_rel_err_max = e.t_rel_err_max;
        row.t_rel_err_mean = e.t_rel_err_mean;
      }
    }
    row.cast_ms = cast_ms_of(row);
    row.clock = row.stats.clock;
    rows.push_back(std::move(row));
  }
}

// Ray types asked for that the scene cannot produce: rows with zero rays.
void BenchmarkRun::add_zero_rows(const MethodState& m, int frame, std::vector<FrameRow>& rows) const {
  for (RayType t : kAllRayTypes)
    if (plan_.zero_rows(t)) {
      FrameRow row = new_row(m, std::string(ray_type_name(t)), 0, frame);
      row.clock = "none";
      row.note = plan_.at(t).reason;
      rows.push_back(std::move(row));
    }
}

// The method's Whitted image, from its own answers on the shared rays: its error against truth's
// goes into every row of the method, and the image into images/ when asked.
void BenchmarkRun::compare_whitted_image(const MethodState& m, const FrameInput& in, const RayTreeResults& res,
                                         std::vector<FrameRow>& rows) {
  const RgbImage img = tracer_->composite(in.tree, res);
  if (truth_) {
    // A row's rmse / psnr_db: the image with the method's answers for that ray type (every
    // bounce) and truth's for every other set, against truth's: the error its own rays cause.
    std::map<std::string, double> by_type;
    for (const auto& r : rows) {
      if (r.clock == "none" || by_type.contains(r.ray_type)) continue;
      RayTreeResults mixed = truth_frame_.res;
      for (std::size_t i = 0; i < in.tree.sets.size(); ++i)
        if (ray_type_name(in.tree.sets[i].type) == r.ray_type) {
          mixed.hits[i] = res.hits[i];
          mixed.occluded[i] = res.occluded[i];
        }
      by_type[r.ray_type] = rmse(tracer_->composite(in.tree, mixed), truth_frame_.image);
    }
    // psnr_ref_db: the method's whole image (all its answers) against the reference.
    const double ref = psnr_against_reference(img, reference().image);
    for (auto& r : rows) {
      if (const auto it = by_type.find(r.ray_type); it != by_type.end()) {
        r.rmse = it->second;
        r.psnr_db = psnr_db(it->second);
      }
      r.psnr_ref_db = ref;
    }
  }
  if (!in.write_images) return;
  write_image_file(img, fmt::format("{}-{}-f{:04d}", scene_.name, m.name, in.frame));
  if (!truth_) return;
  write_image_file(side_by_side(img, truth_frame_.image),
                   fmt::format("{}-{}-vs-groundtruth-f{:04d}", scene_.name, m.name, in.frame));
  write_image_file(error_heat_map(wrong_rays_per_pixel(in.tree, res, truth_frame_.res), truth_frame_.image),
                   fmt::format("{}-{}-errors-f{:04d}", scene_.name, m.name, in.frame));
}

// The thesis's whole frame (only the OQ method has one: rasterized G-buffer, Phong, shadow rays
// initialised on the GPU and cast through the pairing, composite), compared with truth's direct
// light; nothing for a method without a frame renderer.
std::optional<FrameRow> BenchmarkRun::render_frame_row(MethodState& m, const FrameInput& in) {
  FrameRenderer* fr = m.caster->frame_renderer();
  if (!fr) return std::nullopt;
  progress_->update(in.frame, fmt::format("frame {} {} frame", in.frame, m.name));
  FrameRow row = new_row(m, "frame", 0, in.frame);
  const Stopwatch t0;
  const RgbImage img = fr->render_frame(in.camera, light_, row.stats, tracer_->params());
  row.wall_ms = t0.ms();
  row.rays = in.tree.pixels();
  row.cast_ms = cast_ms_of(row);
  row.clock = row.stats.clock;
  if (truth_) {
    row.rmse = rmse(img, truth_frame_.direct);
    row.psnr_db = psnr_db(*row.rmse);
    const std::optional<std::size_t> primary_set = in.tree.find(RayType::primary, 0);
    const FrameShadowAgreement a =
        frame_shadow_agreement(*fr, *truth_, truth_frame_.lit, truth_frame_.res.hits[*primary_set]);
    row.frame_shadow_agreement = a.own_rays;
    row.frame_shadow_agreement_exact = a.exact;
    row.false_occlusion = a.errors.false_occlusion;
    row.false_light = a.errors.false_light;
    row.psnr_ref_db = psnr_against_reference(img, reference().direct);
    const ShadowErrors r = lit_against_reference(lit_pixels(fr->frame_shadow_rays(), fr->frame_shadow_occluded()));
    row.ref_false_occlusion = r.false_occlusion;
    row.ref_false_light = r.false_light;
  }
  if (in.write_images) {
    write_image_file(img, fmt::format("{}-{}-frame-f{:04d}", scene_.name, m.name, in.frame));
    if (truth_)
      write_image_file(side_by_side(img, truth_frame_.direct),
                       fmt::format("{}-{}-frame-vs-groundtruth-direct-f{:04d}", scene_.name, m.name, in.frame));
  }
  return row;
}

void BenchmarkRun::write_truth_images(int frame) const {
  write_image_file(truth_frame_.image, fmt::format("{}-groundtruth-f{:04d}", scene_.name, frame));
  if (want_frame_)
    write_image_file(truth_frame_.direct, fmt::format("{}-groundtruth-direct-f{:04d}", scene_.name, frame));
  if (!separate_reference_) return;
  write_image_file(reference_frame_.image, fmt::format("{}-reference-f{:04d}", scene_.name, frame));
  if (want_frame_)
    write_image_file(reference_frame_.direct, fmt::format("{}-reference-direct-f{:04d}", scene_.name, frame));
}

void BenchmarkRun::add_to_totals(const std::string& method, const FrameRow& r) {
  totals_[method][r.ray_type + "/" + std::to_string(r.bounce)].add(
      r.rays, r.cast_ms, r.ray_type == "shadow" ? r.shadow_agreement : r.hit_agreement);
}

// run.json's final status and summary.
void BenchmarkRun::finish() {
  meta_->set_status(result_.interrupted ? "interrupted" : "complete", result_.frames_done, frames_);
  record_memory();
  for (const auto& [m, per_type] : totals_)
    for (const auto& [rt, t] : per_type)
      meta_->add_summary(m, rt.substr(0, rt.find('/')), std::stoi(rt.substr(rt.find('/') + 1)), t.rays, t.cast_ms,
                         t.frames, t.validated ? std::optional<double>(t.min_agreement) : std::nullopt);
  write_json_file(meta_->document(), result_.out_dir / "run.json");
}

void BenchmarkRun::record_memory() {
  for (const auto& m : methods_) meta_->set_method_memory(m.name, m.caster->memory_info());
  meta_->set_peak_rss(peak_rss_bytes());
}

void BenchmarkRun::print_summary() const {
  fmt::print("\n{:<18} {:<14} {:>7} {:>12} {:>10} {:>10}\n", "method", "rays/bounce", "frames", "cast ms/frm",
             "MRays/s", "min agree");
  for (const auto& [m, per_type] : totals_)
    for (const auto& [rt, t] : per_type)
      fmt::print("{:<18} {:<14} {:>7} {:>12.2f} {:>10.2f} {:>10}\n", m, rt, t.frames,
                 t.frames ? t.cast_ms / t.frames : 0.0, t.cast_ms > 0 ? double(t.rays) / (t.cast_ms * 1e3) : 0.0,
                 t.validated ? fmt::format("{:.5f}", t.min_agreement) : std::string("-"));
  // A packet width Embree has no kernel for on this device is named, as summarize.py labels it.
  for (const auto& m : methods_) {
    const auto d = m.caster->description();
    if (const auto it = d.find("embree_packets"); it != d.end() && it->second.find("emulated") != std::string::npos)
      fmt::print("{}: {} (Embree's {} kernels)\n", m.name, it->second, d.at("embree_isa_used"));
  }
  fmt::print("\nwrote {}\n", (result_.out_dir / "frames.csv").string());
}

FrameRow BenchmarkRun::new_row(const MethodState& m, const std::string& type, int bounce, int frame) const {
  FrameRow row;
  row.scene = scene_.name;
  row.method = m.name;
  row.ray_type = type;
  row.bounce = bounce;
  row.frame = frame;
  row.width = width_;
  row.height = height_;
  row.build_ms = m.build_ms;
  return row;
}

void BenchmarkRun::write_image_file(const RgbImage& img, const std::string& stem) const {
  fs::create_directories(result_.out_dir / "images");
  write_image(img, result_.out_dir / "images" / stem);
}

}  // namespace

fs::path default_out_dir(const std::string& config_name) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  return fs::path("results") / "runs" / (std::string(stamp) + "-" + config_name);
}

RunResult run_benchmark(const BenchConfig& config, const RunOptions& options) {
  return BenchmarkRun(config, options).run();
}

}  // namespace oqbench
