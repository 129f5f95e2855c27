#include "bench/frame_loop.hpp"

#include "bench/camera_config.hpp"
#include "bench/config_table.hpp"
#include "bench/csv_writer.hpp"
#include "bench/frame_accuracy.hpp"
#include "bench/image_output.hpp"
#include "bench/json_file.hpp"
#include "bench/method_registry.hpp"
#include "bench/metrics.hpp"
#include "bench/progress.hpp"
#include "bench/run_metadata.hpp"
#include "bench/scene_source.hpp"
#include "bench/ray_plan.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "bench/whitted_config.hpp"
#include "renderer/whitted/whitted_render.hpp"
#include "renderer/whitted/whitted_tracer.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/core/stopwatch.hpp"
#include "renderer/core/secondary_rays.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <map>
#include <memory>

namespace oq {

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

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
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
};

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
  RunResult result;
  // ---- plan: camera path and methods are checked before anything is loaded ----------------
  for (const auto& m : config.run.methods) {
    bool known = false;
    for (const auto& n : method_names()) known = known || n == m;
    if (!known)
      throw InputError(fmt::format("{}: run.methods: unknown method '{}' (known: {})", config.file, m,
                                   fmt::join(method_names(), ", ")));
  }

  const Stopwatch t_load;
  Scene scene = load_scene(config.scene);
  const double load_ms = t_load.ms();
  const SceneStats stats = scene.stats();
  const glm::vec3 light = scene_light(config.scene, scene);
  if (!options.quiet) {
    fmt::print(
        "scene {}: {} triangles ({} degenerate), {} materials, bounds ({:.4g}, {:.4g}, {:.4g}) - ({:.4g}, {:.4g}, "
        "{:.4g}), loaded in {:.0f} ms\n",
        scene.name, stats.triangles, stats.degenerate_triangles, stats.materials, stats.bounds.lo.x, stats.bounds.lo.y,
        stats.bounds.lo.z, stats.bounds.hi.x, stats.bounds.hi.y, stats.bounds.hi.z, load_ms);
    for (const auto& w : scene.warnings) fmt::print(stderr, "warning: {}\n", w);
  }

  toml::table camera_table = config.camera;
  ConfigTable camera_reader(camera_table, "camera", config.file);
  std::unique_ptr<CameraPath> path = parse_camera_config(camera_reader, default_pose(config.scene, scene));
  const int frames = path->frames();
  result.frames_planned = frames;

  const int W = config.render.width, H = config.render.height;
  const bool want_frame = contains(config.run.ray_types, "frame");

  // ---- what the scene needs: materials for ray tracing, the ray plan, the Whitted tracer -------
  toml::table shading_table = config.shading;
  ConfigTable shading_reader(shading_table, "shading", config.file);
  const ShadingConfig shading = parse_shading_config(shading_reader, scene);
  const std::vector<OpticalProperties> optics = scene_optics(scene, shading);
  const RayPlan plan =
      make_ray_plan(scene, optics, light, config.run.ray_types, config.run.ray_types_explicit, config.render.max_depth);
  for (const auto& w : plan.warnings) fmt::print(stderr, "warning: {}\n", w);
  const WhittedTracer tracer(scene, optics, light, whitted_params(plan, shading));

  // ---- output folder, run.json (status "running"), frames.csv ---------------------------------
  result.out_dir = options.out_dir.empty() ? default_out_dir(config.name) : options.out_dir;
  fs::create_directories(result.out_dir);
  RunMetadata meta(config, scene, stats, light, options.command_line);
  meta.set_ray_plan(ray_plan_table(plan));
  meta.set_status("running", 0, frames);
  write_json_file(meta.document(), result.out_dir / "run.json");
  CsvWriter csv(result.out_dir / "frames.csv");
  // From here on a failure is recorded in run.json ("failed", with the error) before it propagates:
  // the frames already written stay, and a reader can tell a failed run from a running one.
  try {
    // ---- methods, each built once (timed) ---------------------------------------------------------
    std::vector<MethodState> methods;
    for (const auto& name : config.run.methods) {
      MethodState m{name, make_method(name, config), 0.0};
      const Stopwatch t0;
      m.caster->build(scene);
      m.build_ms = t0.ms();
      meta.add_method(name, m.build_ms, m.caster->build_info(), m.caster->description());
      methods.push_back(std::move(m));
    }
    // The ground truth used for validation: the "truth" method if it runs, else a private one.
    RayCaster* truth = nullptr;
    std::unique_ptr<RayCaster> own_truth;
    if (config.run.validate) {
      for (auto& m : methods)
        if (m.name == "truth") truth = m.caster.get();
      if (!truth) {
        own_truth = make_reference_caster("truth", config.reference);
        own_truth->build(scene);
        truth = own_truth.get();
      }
    }
    // The frame's rays are derived from one set of hits (an Embree 16-wide packet tracer of its own,
    // untimed), so that every method casts exactly the same secondary rays.
    std::unique_ptr<RayCaster> setup = make_reference_caster("embree-packet16", config.reference);
    setup->build(scene);
    write_json_file(meta.document(), result.out_dir / "run.json");

    // ---- frames -----------------------------------------------------------------------------------
    Progress progress(frames, options.progress && stderr_is_terminal());
    std::map<std::string, std::map<std::string, Totals>> totals;  // method -> "type/bounce"
    const std::size_t N = std::size_t(W) * std::size_t(H);
    RayTreeResults truth_res;
    RgbImage truth_image, truth_direct;
    std::vector<std::uint8_t> truth_lit;  // truth's direct-light decisions per pixel (frame rows)
    bool truth_valid = false;
    CameraPose truth_pose;
    std::vector<long long> image_frames;
    for (long long f : config.run.image_frames) image_frames.push_back(f < 0 ? frames + f : f);
    auto requested = [&](RayType t) { return plan.at(t).run; };

    for (int frame = 0; frame < frames; ++frame) {
      if (options.stop && options.stop->load()) {
        result.interrupted = true;
        break;
      }
      const CameraPose pose = path->at(frame);
      const PinholeCamera camera(pose, W, H);
      const bool write_images =
          config.run.images && std::find(image_frames.begin(), image_frames.end(), frame) != image_frames.end();

      // The shared rays of this frame: every (ray type, bounce) set the plan casts.
      RayTreeResults setup_res;
      const RayTree tree = trace_ray_tree(*setup, tracer, camera, &setup_res);
      const std::optional<std::size_t> primary_set = tree.find(RayType::primary, 0);
      const std::optional<std::size_t> shadow0 = tree.find(RayType::shadow, 0);
      // Ground truth of this frame (reused while the camera does not move: same rays).
      if (truth && !(truth_valid && same_pose(pose, truth_pose))) {
        truth_res = trace_tree(*truth, camera, tree);
        truth_image = tracer.composite(tree, truth_res);
        // Direct light with shadows only (what the OQ method's frame path renders); when the plan
        // casts no shadow rays the ground truth casts its own, by the same rule.
        if (want_frame) {
          RayImage own_shadows;
          std::vector<std::uint8_t> own_occluded;
          if (!shadow0) {
            own_shadows = make_shadow_rays(scene, truth_res.hits[*primary_set], W, H, camera.origin(), light);
            own_occluded.assign(N, 0);
            FrameStats ignored;
            truth->trace_occluded(RaySet{RayType::shadow, 0}, own_shadows, own_occluded, ignored);
          }
          const RayImage& shadow_rays = shadow0 ? tree.sets[*shadow0].rays : own_shadows;
          const std::span<const std::uint8_t> occluded =
              shadow0 ? std::span<const std::uint8_t>(truth_res.occluded[*shadow0])
                      : std::span<const std::uint8_t>(own_occluded);
          truth_direct =
              shade_direct(scene, camera, light, truth_res.hits[*primary_set], &shadow_rays, occluded, tracer.params());
          truth_lit = lit_pixels(shadow_rays, occluded);
        }
        truth_valid = true;
        truth_pose = pose;
      }

      std::vector<FrameRow> rows;
      for (auto& m : methods) {
        RayTreeResults res;
        res.resize_for(tree);
        std::vector<FrameRow> mrows;
        auto new_row = [&](const std::string& type, int bounce) {
          FrameRow row;
          row.scene = scene.name;
          row.method = m.name;
          row.ray_type = type;
          row.bounce = bounce;
          row.frame = frame;
          row.width = W;
          row.height = H;
          row.build_ms = m.build_ms;
          return row;
        };
        for (std::size_t i = 0; i < tree.sets.size(); ++i) {
          const RayTreeSet& set = tree.sets[i];
          if (!requested(set.type)) {
            // Not benchmarked in this run (e.g. primary rays of a shadow-only run): the shared
            // answers stand in, so the image shows only what the method did cast.
            res.hits[i] = setup_res.hits[i];
            res.occluded[i] = setup_res.occluded[i];
            continue;
          }
          const std::string type(ray_type_name(set.type));
          progress.update(frame, fmt::format("frame {} {} {} {}", frame, m.name, type, set.bounce));
          FrameRow row = new_row(type, set.bounce);
          const Stopwatch t0;
          trace_set(*m.caster, camera, tree, i, res, row.stats);
          row.wall_ms = t0.ms();
          row.rays = set.camera ? N : set.active;
          row.hits = set_hits(tree, i, res);
          if (truth) {
            if (set.occlusion()) {
              row.shadow_agreement = set_agreement(tree, i, res, truth_res);
            } else {
              row.hit_agreement = hit_agreement(res.hits[i], truth_res.hits[i], set.rays, set.camera);
              row.triangle_agreement = triangle_agreement(res.hits[i], truth_res.hits[i], set.rays, set.camera);
            }
          }
          row.cast_ms = cast_ms_of(row);
          row.clock = row.stats.clock;
          mrows.push_back(std::move(row));
        }
        // Ray types asked for that the scene cannot produce: rows with zero rays.
        for (RayType t : kAllRayTypes)
          if (plan.zero_rows(t)) {
            FrameRow row = new_row(std::string(ray_type_name(t)), 0);
            row.clock = "none";
            row.note = plan.at(t).reason;
            mrows.push_back(std::move(row));
          }
        // The method's Whitted image, from its own answers on the shared rays.
        if (truth || write_images) {
          const RgbImage img = tracer.composite(tree, res);
          if (truth) {
            const double e = rmse(img, truth_image);
            for (auto& r : mrows) {
              r.rmse = e;
              r.psnr_db = psnr_db(e);
            }
          }
          if (write_images) {
            fs::create_directories(result.out_dir / "images");
            write_image(img, result.out_dir / "images" / fmt::format("{}-{}-f{:04d}", scene.name, m.name, frame));
            if (truth)
              write_image(
                  side_by_side(img, truth_image),
                  result.out_dir / "images" / fmt::format("{}-{}-vs-groundtruth-f{:04d}", scene.name, m.name, frame));
          }
        }
        if (want_frame) {
          // The thesis's whole frame (only the OQ method has one): rasterized G-buffer, Phong,
          // shadow rays initialised on the GPU and cast through the pairing, composite.
          if (FrameRenderer* fr = m.caster->frame_renderer()) {
            progress.update(frame, fmt::format("frame {} {} frame", frame, m.name));
            FrameRow row = new_row("frame", 0);
            const Stopwatch t0;
            const RgbImage img = fr->render_frame(camera, light, row.stats, tracer.params());
            row.wall_ms = t0.ms();
            row.rays = N;
            row.cast_ms = cast_ms_of(row);
            row.clock = row.stats.clock;
            if (truth) {
              row.rmse = rmse(img, truth_direct);
              row.psnr_db = psnr_db(*row.rmse);
              const FrameShadowAgreement a =
                  frame_shadow_agreement(*fr, *truth, truth_lit, truth_res.hits[*primary_set]);
              row.frame_shadow_agreement = a.own_rays;
              row.frame_shadow_agreement_exact = a.exact;
            }
            if (write_images) {
              fs::create_directories(result.out_dir / "images");
              write_image(img,
                          result.out_dir / "images" / fmt::format("{}-{}-frame-f{:04d}", scene.name, m.name, frame));
              if (truth)
                write_image(side_by_side(img, truth_direct),
                            result.out_dir / "images" /
                                fmt::format("{}-{}-frame-vs-groundtruth-direct-f{:04d}", scene.name, m.name, frame));
            }
            mrows.push_back(std::move(row));
          }
        }
        for (auto& r : mrows) {
          Totals& t = totals[m.name][r.ray_type + "/" + std::to_string(r.bounce)];
          t.rays += r.rays;
          t.cast_ms += r.cast_ms;
          t.frames += 1;
          const auto& ag = r.ray_type == "shadow" ? r.shadow_agreement : r.hit_agreement;
          if (ag) {
            t.validated = true;
            t.min_agreement = std::min(t.min_agreement, *ag);
          }
          rows.push_back(std::move(r));
        }
      }
      if (write_images && truth) {
        fs::create_directories(result.out_dir / "images");
        write_image(truth_image, result.out_dir / "images" / fmt::format("{}-groundtruth-f{:04d}", scene.name, frame));
        if (want_frame)
          write_image(truth_direct,
                      result.out_dir / "images" / fmt::format("{}-groundtruth-direct-f{:04d}", scene.name, frame));
      }
      for (const auto& r : rows) csv.write(r);
      csv.flush();
      result.frames_done = frame + 1;
      progress.update(frame + 1, "");
    }
    progress.finish();

    meta.set_status(result.interrupted ? "interrupted" : "complete", result.frames_done, frames);
    for (const auto& [m, per_type] : totals)
      for (const auto& [rt, t] : per_type)
        meta.add_summary(m, rt.substr(0, rt.find('/')), std::stoi(rt.substr(rt.find('/') + 1)), t.rays, t.cast_ms,
                         t.frames, t.validated ? std::optional<double>(t.min_agreement) : std::nullopt);
    write_json_file(meta.document(), result.out_dir / "run.json");

    if (!options.quiet) {
      fmt::print("\n{:<18} {:<14} {:>7} {:>12} {:>10} {:>10}\n", "method", "rays/bounce", "frames", "cast ms/frm",
                 "MRays/s", "min agree");
      for (const auto& [m, per_type] : totals)
        for (const auto& [rt, t] : per_type)
          fmt::print("{:<18} {:<14} {:>7} {:>12.2f} {:>10.2f} {:>10}\n", m, rt, t.frames,
                     t.frames ? t.cast_ms / t.frames : 0.0, t.cast_ms > 0 ? double(t.rays) / (t.cast_ms * 1e3) : 0.0,
                     t.validated ? fmt::format("{:.5f}", t.min_agreement) : std::string("-"));
      fmt::print("\nwrote {}\n", (result.out_dir / "frames.csv").string());
    }
  } catch (const std::exception& e) {
    meta.set_failed(e.what(), result.frames_done, frames);
    write_json_file(meta.document(), result.out_dir / "run.json");
    throw;
  }
  return result;
}

}  // namespace oq
