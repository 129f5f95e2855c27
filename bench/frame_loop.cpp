#include "bench/frame_loop.hpp"

#include "bench/camera_config.hpp"
#include "bench/config_table.hpp"
#include "bench/csv_writer.hpp"
#include "bench/image_output.hpp"
#include "bench/json_file.hpp"
#include "bench/method_registry.hpp"
#include "bench/metrics.hpp"
#include "bench/progress.hpp"
#include "bench/run_metadata.hpp"
#include "bench/scene_source.hpp"
#include "bench/shading.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/core/secondary_rays.hpp"
#include "renderer/oq/oq_method.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <memory>

namespace oq {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct MethodState {
  std::string name;
  std::unique_ptr<RayCaster> caster;  // null for "truth" when it is the validator (see below)
  double build_ms = 0.0;
};

// Per frame results of one method.
struct FrameResults {
  std::vector<Hit> primary;
  std::vector<std::uint8_t> occluded;
};

bool same_pose(const CameraPose& a, const CameraPose& b) {
  return a.position == b.position && a.forward == b.forward && a.up == b.up &&
         a.fov_y_deg == b.fov_y_deg;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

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

  const auto t_load = Clock::now();
  Scene scene = load_scene(config.scene);
  const double load_ms = ms_since(t_load);
  const SceneStats stats = scene.stats();
  const glm::vec3 light = scene_light(config.scene, scene);
  if (!options.quiet) {
    fmt::print("scene {}: {} triangles ({} degenerate), {} materials, bounds ({:.4g}, {:.4g}, {:.4g}) - ({:.4g}, {:.4g}, {:.4g}), loaded in {:.0f} ms\n",
               scene.name, stats.triangles, stats.degenerate_triangles, stats.materials,
               stats.bounds.lo.x, stats.bounds.lo.y, stats.bounds.lo.z, stats.bounds.hi.x,
               stats.bounds.hi.y, stats.bounds.hi.z, load_ms);
    for (const auto& w : scene.warnings) fmt::print(stderr, "warning: {}\n", w);
  }

  toml::table camera_table = config.camera;
  ConfigTable camera_reader(camera_table, "camera", config.file);
  std::unique_ptr<CameraPath> path = parse_camera_config(camera_reader, default_pose(config.scene, scene));
  const int frames = path->frames();
  result.frames_planned = frames;

  const int W = config.render.width, H = config.render.height;
  const bool want_primary = contains(config.run.ray_types, "primary");
  const bool want_shadow = contains(config.run.ray_types, "shadow");
  const bool want_frame = contains(config.run.ray_types, "frame");
  // Shadow rays are made when shadow rows are asked for, or as the ground truth of frame rows.
  const bool make_shadows = want_shadow || want_frame;

  // ---- output folder, run.json (status "running"), frames.csv ---------------------------------
  result.out_dir = options.out_dir.empty() ? default_out_dir(config.name) : options.out_dir;
  fs::create_directories(result.out_dir);
  RunMetadata meta(config, scene, stats, light, options.command_line);
  meta.set_status("running", 0, frames);
  write_json_file(meta.document(), result.out_dir / "run.json");
  CsvWriter csv(result.out_dir / "frames.csv");

  // ---- methods, each built once (timed) ---------------------------------------------------------
  std::vector<MethodState> methods;
  for (const auto& name : config.run.methods) {
    MethodState m{name, make_method(name, config), 0.0};
    const auto t0 = Clock::now();
    m.caster->build(scene);
    m.build_ms = ms_since(t0);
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
  // Secondary rays are derived from one set of primary hits (an Embree 16-wide packet tracer of
  // its own, untimed), so that every method casts exactly the same shadow rays.
  std::unique_ptr<RayCaster> setup;
  if (make_shadows) {
    setup = make_reference_caster("embree-packet16", config.reference);
    setup->build(scene);
  }
  write_json_file(meta.document(), result.out_dir / "run.json");

  // ---- frames -----------------------------------------------------------------------------------
  Progress progress(frames, options.progress && stderr_is_terminal());
  std::map<std::string, std::map<std::string, Totals>> totals;  // method -> ray type
  const std::size_t N = std::size_t(W) * std::size_t(H);
  std::vector<Hit> setup_primary(N), truth_primary(N);
  std::vector<std::uint8_t> truth_occluded(N);
  RgbImage truth_image;
  RayImage shadow_rays;
  bool truth_valid = false;
  CameraPose truth_pose;
  std::vector<long long> image_frames;
  for (long long f : config.run.image_frames) image_frames.push_back(f < 0 ? frames + f : f);

  for (int frame = 0; frame < frames; ++frame) {
    if (options.stop && options.stop->load()) {
      result.interrupted = true;
      break;
    }
    const CameraPose pose = path->at(frame);
    const PinholeCamera camera(pose, W, H);
    const bool write_images = config.run.images && std::find(image_frames.begin(), image_frames.end(), frame) != image_frames.end();

    // Shared rays of this frame.
    if (make_shadows) {
      FrameStats ignored;
      setup->trace_primary(camera, setup_primary, ignored);
      shadow_rays = make_shadow_rays(scene, setup_primary, W, H, camera.origin(), light);
    }
    // Ground truth of this frame (reused while the camera does not move).
    if (truth && !(truth_valid && same_pose(pose, truth_pose))) {
      FrameStats ignored;
      truth->trace_primary(camera, truth_primary, ignored);
      if (make_shadows) truth->trace_occluded(shadow_rays, truth_occluded, ignored);
      truth_image = shade_direct(scene, camera, light, truth_primary, make_shadows ? &shadow_rays : nullptr,
                                 truth_occluded);
      truth_valid = true;
      truth_pose = pose;
    }

    std::vector<FrameRow> rows;
    for (auto& m : methods) {
      FrameResults res;
      res.primary.assign(N, Hit{});
      res.occluded.assign(N, 0);
      std::vector<FrameRow> mrows;
      for (const auto& rt : config.run.ray_types) {
        progress.update(frame, fmt::format("frame {} {} {}", frame, m.name, rt));
        FrameRow row;
        row.scene = scene.name;
        row.method = m.name;
        row.ray_type = rt;
        row.frame = frame;
        row.width = W;
        row.height = H;
        row.build_ms = m.build_ms;
        const auto t0 = Clock::now();
        if (rt == "primary") {
          m.caster->trace_primary(camera, res.primary, row.stats);
          row.wall_ms = ms_since(t0);
          row.rays = N;
          for (const Hit& h : res.primary) row.hits += h.hit() ? 1 : 0;
          if (truth) {
            row.hit_agreement = hit_agreement(res.primary, truth_primary);
            row.triangle_agreement = triangle_agreement(res.primary, truth_primary);
          }
        } else if (rt == "frame") {
          // The thesis's whole frame (only the OQ method has one): rasterized G-buffer, Phong,
          // shadow rays initialised on the GPU and cast through the pairing, composite.
          auto* oqm = dynamic_cast<OqMethod*>(m.caster.get());
          if (!oqm) continue;
          const FrameImage fi = oqm->render_frame(camera, light, row.stats);
          row.wall_ms = ms_since(t0);
          row.rays = N;
          double total = 0.0;
          for (const auto& [pass, ms] : row.stats.pass_ms)
            if (pass != "readback" && pass != "query_wait") total += ms;
          row.stats.cast_ms = total;
          RgbImage img{fi.width, fi.height, std::vector<glm::vec3>(N)};
          for (std::size_t i = 0; i < N; ++i)
            img.pixels[i] = glm::vec3(fi.rgb[3 * i], fi.rgb[3 * i + 1], fi.rgb[3 * i + 2]) / 255.f;
          if (truth) {
            row.rmse = rmse(img, truth_image);
            row.psnr_db = psnr_db(*row.rmse);
          }
          if (write_images) {
            fs::create_directories(result.out_dir / "images");
            write_image(img, result.out_dir / "images" / fmt::format("{}-{}-frame-f{:04d}", scene.name, m.name, frame));
          }
        } else {
          m.caster->trace_occluded(shadow_rays, res.occluded, row.stats);
          row.wall_ms = ms_since(t0);
          row.rays = shadow_rays.active_count();
          for (std::size_t i = 0; i < N; ++i) row.hits += shadow_rays.rays[i].active() && res.occluded[i] ? 1 : 0;
          if (truth) row.shadow_agreement = shadow_agreement(shadow_rays, res.occluded, truth_occluded);
        }
        row.cast_ms = row.stats.cast_ms >= 0.0 ? row.stats.cast_ms : row.wall_ms;
        row.clock = row.stats.clock;
        mrows.push_back(std::move(row));
      }
      // The shaded image of the frame: the method's own primary hits (or the shared ones when
      // primary rays are not benchmarked) and its shadow results.
      if (truth || write_images) {
        // Ray types the method did not cast this run come from the shared set-up (primary hits)
        // or the ground truth (occlusion), so the error shows only what it did cast.
        const std::vector<Hit>& prim = want_primary ? res.primary : (make_shadows ? setup_primary : truth_primary);
        const std::vector<std::uint8_t>& occ = want_shadow ? res.occluded : truth_occluded;
        RgbImage img = shade_direct(scene, camera, light, prim, make_shadows ? &shadow_rays : nullptr,
                                    make_shadows ? std::span<const std::uint8_t>(occ)
                                                 : std::span<const std::uint8_t>());
        if (truth) {
          const double e = rmse(img, truth_image);
          for (auto& r : mrows) {
            if (r.ray_type == "frame") continue;  // its own image, compared above
            r.rmse = e;
            r.psnr_db = psnr_db(e);
          }
        }
        if (write_images) {
          fs::create_directories(result.out_dir / "images");
          write_image(img, result.out_dir / "images" / fmt::format("{}-{}-f{:04d}", scene.name, m.name, frame));
        }
      }
      for (auto& r : mrows) {
        Totals& t = totals[m.name][r.ray_type];
        t.rays += r.rays;
        t.cast_ms += r.cast_ms;
        t.frames += 1;
        const auto& ag = r.ray_type == "primary" ? r.hit_agreement : r.shadow_agreement;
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
      meta.add_summary(m, rt, t.rays, t.cast_ms, t.frames, t.validated ? std::optional<double>(t.min_agreement) : std::nullopt);
  write_json_file(meta.document(), result.out_dir / "run.json");

  if (!options.quiet) {
    fmt::print("\n{:<18} {:<8} {:>7} {:>12} {:>10} {:>10}\n", "method", "rays", "frames", "cast ms/frm", "MRays/s", "min agree");
    for (const auto& [m, per_type] : totals)
      for (const auto& [rt, t] : per_type)
        fmt::print("{:<18} {:<8} {:>7} {:>12.2f} {:>10.2f} {:>10}\n", m, rt, t.frames,
                   t.frames ? t.cast_ms / t.frames : 0.0, t.cast_ms > 0 ? double(t.rays) / (t.cast_ms * 1e3) : 0.0,
                   t.validated ? fmt::format("{:.5f}", t.min_agreement) : std::string("-"));
    fmt::print("\nwrote {}\n", (result.out_dir / "frames.csv").string());
  }
  return result;
}

}  // namespace oq
