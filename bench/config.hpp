#pragma once
// The configuration of a run, read and checked once, before anything is loaded: [scene],
// [render], [camera], [run], [shading], [reference], [oq], [gl]. Every key has a default
// (docs/configuration.md); unknown keys, wrong types and bad values are errors. Only what needs
// the scene is resolved once it is loaded: the camera's view keys left to the scene's own view
// (bench/camera_build.hpp) and the material names of [shading.materials].
#include "bench/camera_spec.hpp"
#include "bench/config_site.hpp"
#include "bench/reconstruction.hpp"
#include "bench/whitted_config.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/ray_type.hpp"
#include "renderer/oq/oq_params.hpp"

#include <glm/glm.hpp>

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace oqbench {

struct SceneConfig {
  std::string path = "builtin:default-room";  // as written in the config
  std::filesystem::path resolved;             // absolute file path (empty for builtin scenes)
  std::string name;                           // CSV scene name (default: file stem / builtin name)
  std::optional<glm::vec3> light;             // point light; default: the scene's own or derived
  long long object_triangles = 100000;        // builtin:default-room only
};

struct RenderConfig {
  int width = 1024;
  int height = 768;
  int max_depth = 3;  // bounces of reflection / refraction rays (0: direct light only)
  // Approximations (exact defaults; their cost is measured against the run's reference, see
  // RunConfig): the offset rule of secondary ray origins times this (renderer/core/secondary_rays.hpp);
  // the fraction of the resolution in x and y that is cast, the image reconstructed to the full
  // resolution ("nearest" | "bilinear").
  float ray_offset_scale = 1.f;
  double resolution_scale = 1.0;
  Reconstruction reconstruction = Reconstruction::Bilinear;
  // Aila and Laine's ambient-occlusion and diffuse rays (ray types "ao" and "diffuse",
  // renderer/core/sampled_rays.hpp): samples per pixel (their framework's 32), the AO rays' reach in
  // scene units (unset: a tenth of the scene's bounding-box diagonal), the seed of the per-pixel
  // rotation, and whether to rotate at all.
  int ao_samples = 32;
  int diffuse_samples = 32;
  std::optional<double> ao_radius;
  std::uint64_t sample_seed = 1;
  bool sample_rotation = true;
};

struct RunConfig {
  std::vector<std::string> methods = {"oq", "embree-single", "embree-packet16", "truth"};
  std::vector<RayType> ray_types = {RayType::primary, RayType::shadow, RayType::reflection, RayType::refraction};
  bool ray_types_explicit = false;  // ray_types was given: types the scene cannot produce warn
  // The OQ method's whole GPU frame (rasterized G-buffer, Phong, shadow rays built on the GPU and
  // cast through its pairing, composite): its rows have ray_type "frame". Methods without a frame
  // renderer have none.
  bool frame_path = false;
  bool validate = true;
  bool images = false;
  std::vector<long long> image_frames = {0, -1};  // frames whose images are written; < 0 counts from the end
  // The reference every approximation is measured against (psnr_ref_db, ref_false_*): truth on
  // the exact rays (offset scale 1, full resolution) and, with deep_reference, reflection and
  // refraction down to reference_depth bounces with min_throughput 0.
  bool deep_reference = true;
  int reference_depth = 8;
  // The reference's AO and diffuse samples a pixel (0: the run's own counts): with more, its AO
  // and diffuse-hit images converge, and psnr_ref_db of the ao and diffuse rows measures what the
  // run's sample count costs (the reference's first samples are the run's rays).
  int reference_samples = 0;
  // Refuse a run whose memory estimate (bench/memory_estimate.hpp) exceeds the memory available.
  bool memory_check = true;
  // The tracer whose hits every frame's secondary rays are derived from (untimed), so that every
  // method casts the same rays: a reference method's name. embree-packet16 is the fast one; truth
  // makes the rays the same on every machine (Embree's choice between tied triangles follows its
  // ISA and CPU, and a secondary ray starts from the triangle chosen).
  std::string setup_tracer = "embree-packet16";
};

struct BenchConfig {
  std::string file;  // the config file ("<builtin>" for the embedded default)
  std::string name;  // config name used in the output folder (file stem)
  SceneConfig scene;
  RenderConfig render;
  RunConfig run;
  ReferenceOptions reference;  // [reference] embree_robust, embree_isa, truth_max_leaf_triangles
  CameraSpec camera;           // [camera] (bench/camera_config.hpp)
  ShadingConfig shading;       // [shading] (bench/whitted_config.hpp)
  oq::OqParams oq;             // [oq] and [gl] (bench/oq_config.hpp), checked even when "oq" does not run
  toml::table input;           // the whole document after --set overrides, for run.json
  // Where each key of the file was written (for the errors found once the scene is loaded).
  std::shared_ptr<const SourcePositions> positions = std::make_shared<SourcePositions>();
};

// A section of the document as given (an empty table when absent), for run.json.
toml::table section_as_given(const BenchConfig& config, std::string_view section);

// Where "scenes:<relative>" paths are looked up: `scenes_dir` if non-empty, else $OQBENCH_SCENES,
// else <source tree>/../shared/scenes, else ./../shared/scenes.
std::filesystem::path scenes_root(const std::filesystem::path& scenes_dir);

// Parses `file` (TOML), applies "section.key=value" overrides (value parsed as TOML, or taken as a
// string when it is not TOML), resolves the scene path. Throws InputError naming file/line/key.
BenchConfig load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                        const std::filesystem::path& scenes_dir = {});
// The embedded default run (builtin:default-room) with the overrides applied.
BenchConfig default_config(const std::vector<std::string>& overrides, const std::filesystem::path& scenes_dir = {});

// Every key of every section ("render.width", ..., sorted): the keys the parser reads from a config
// whose sections are all present and empty, the default camera path's (`oqbench config-keys`; a
// key read only when another is set, like a material's, is not among them; [shading.materials] is,
// as "shading.materials").
std::vector<std::string> config_keys();

// Applies one "section.key=value" override to a document (exposed for tests).
void apply_override(toml::table& doc, const std::string& assignment);

}  // namespace oqbench
