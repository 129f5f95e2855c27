#include "bench/config.hpp"

#include "bench/camera_config.hpp"
#include "bench/config_table.hpp"
#include "bench/method_registry.hpp"
#include "bench/oq_config.hpp"
#include "bench/path_name.hpp"
#include "bench/scene_source.hpp"
#include "reference/embree_device.hpp"
#include "renderer/core/contains.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/core/ray_type.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#ifndef OQ_SOURCE_DIR
#define OQ_SOURCE_DIR "."
#endif

namespace oqbench {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kSections = {"scene", "render", "camera", "run", "shading", "reference", "oq", "gl"};

toml::table parse_document(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: {}", file, b.line, b.column, e.description()));
  }
}

void set_path(toml::table& doc, const std::vector<std::string>& keys, toml::node&& value) {
  toml::table* t = &doc;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    toml::node* n = t->get(keys[i]);
    if (!n) {
      t->insert(keys[i], toml::table{});
      n = t->get(keys[i]);
    }
    t = n->as_table();
    if (!t) throw InputError(fmt::format("--set: '{}' is not a table", keys[i]));
  }
  t->insert_or_assign(keys.back(), std::move(value));
}

// A copy of the document's table `name` (an empty table when absent).
toml::table section_of(const toml::table& doc, std::string_view name) {
  const toml::table* t = doc[name].as_table();
  return t ? *t : toml::table{};
}

std::string file_stem_name(const fs::path& p) {
  std::string s = p.filename().string();
  for (const char* ext : {".xz", ".obj", ".toml"})
    if (s.size() > std::strlen(ext) && s.ends_with(ext)) s.resize(s.size() - std::strlen(ext));
  return s;
}

}  // namespace

void apply_override(toml::table& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected section.key=value", assignment));
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> keys;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError(fmt::format("--set '{}': empty key part", assignment));
    keys.push_back(part);
  }
  if (keys.size() < 2)
    throw InputError(fmt::format("--set '{}': expected section.key=value (e.g. render.width=640)", assignment));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    parsed.insert("v", value);  // plain text: a string
  }
  toml::node* v = parsed.get("v");
  set_path(doc, keys, std::move(*v));
}

fs::path scenes_root(const fs::path& scenes_dir) {
  if (!scenes_dir.empty()) return fs::absolute(scenes_dir);
  if (const char* env = std::getenv("OQBENCH_SCENES"); env && *env) return fs::absolute(env);
  const fs::path beside_source = fs::path(OQ_SOURCE_DIR) / ".." / "shared" / "scenes";
  std::error_code ec;
  if (fs::exists(beside_source, ec)) {
    const fs::path canonical = fs::weakly_canonical(beside_source, ec);
    if (!ec) return canonical;
  }
  return fs::absolute(fs::path("..") / "shared" / "scenes");
}

namespace {

void read_scene(ConfigTable& root, const fs::path& base_dir, const fs::path& scenes_dir, BenchConfig& c) {
  if (auto t = root.table("scene")) {
    c.scene.path = t->get_string("path", c.scene.path);
    c.scene.name = t->get_string("name", "");
    if (const std::string why = path_name_problem(c.scene.name); !c.scene.name.empty() && !why.empty())
      t->fail("name", fmt::format("'{}' {}: the scene name begins the name of every image the run writes",
                                  printable_name(c.scene.name), why));
    if (t->has("light")) {
      c.scene.light = t->get_vec3("light", glm::vec3(0.f));
      check_light_range(*c.scene.light, t->where("light"));
    }
    c.scene.object_triangles = t->get_int("object_triangles", c.scene.object_triangles, 18, 20'000'000);
    t->finish();
    if (c.scene.path.empty()) t->fail("path", "must not be empty");
  }
  const std::string& p = c.scene.path;
  if (p.starts_with("builtin:")) {
    if (p != "builtin:default-room")
      throw InputError(
          fmt::format("{}: scene.path: unknown builtin scene '{}' (known: builtin:default-room)", c.file, p));
    if (c.scene.name.empty()) c.scene.name = "default-room";
  } else {
    fs::path resolved = p.starts_with("scenes:") ? scenes_root(scenes_dir) / p.substr(7) : fs::path(p);
    if (resolved.is_relative()) resolved = base_dir / resolved;
    std::error_code ec;
    c.scene.resolved = fs::weakly_canonical(resolved, ec);
    if (ec)
      throw InputError(
          fmt::format("{}: scene.path: {} cannot be resolved: {}", c.file, resolved.string(), ec.message()));
    if (!c.scene.name.empty()) return;  // given, and checked above
    c.scene.name = file_stem_name(c.scene.resolved);
    if (const std::string why = path_name_problem(c.scene.name); !why.empty())
      throw InputError(
          fmt::format("{}: scene.path: the file's name gives the scene name '{}', which {}: give "
                      "[scene] name",
                      c.file, printable_name(c.scene.name), why));
  }
}

void read_render(ConfigTable& root, RenderConfig& r) {
  auto t = root.table("render");
  if (!t) return;
  r.width = int(t->get_int("width", r.width, 1, 16384));
  r.height = int(t->get_int("height", r.height, 1, 16384));
  r.max_depth = int(t->get_int("max_depth", r.max_depth, 0, 8));
  const double offset = t->get_double("ray_offset_scale", r.ray_offset_scale);
  if (!(offset >= 0.0 && offset <= 1e6)) t->fail("ray_offset_scale", "must be within [0, 1e6]");
  r.ray_offset_scale = float(offset);
  r.resolution_scale = t->get_double("resolution_scale", r.resolution_scale);
  if (!(r.resolution_scale > 0.0 && r.resolution_scale <= 1.0)) t->fail("resolution_scale", "must be within (0, 1]");
  const std::string reconstruction =
      t->get_choice("reconstruction", reconstruction_name(r.reconstruction),
                    {reconstruction_name(Reconstruction::Nearest), reconstruction_name(Reconstruction::Bilinear)});
  r.reconstruction = reconstruction == reconstruction_name(Reconstruction::Nearest) ? Reconstruction::Nearest
                                                                                    : Reconstruction::Bilinear;
  r.ao_samples = int(t->get_int("ao_samples", r.ao_samples, 0, 4096));
  r.diffuse_samples = int(t->get_int("diffuse_samples", r.diffuse_samples, 0, 4096));
  const double radius = t->get_double("ao_radius", 0.0);  // asked for even when absent (config_keys)
  if (t->has("ao_radius")) {
    if (!(radius > 0.0 && float(radius) > 0.f && radius <= 1e30))
      t->fail("ao_radius", "must be a positive number of scene units (at least 1e-45, at most 1e30)");
    r.ao_radius = radius;
  }
  r.sample_seed =
      std::uint64_t(t->get_int("sample_seed", (long long)r.sample_seed, 0, std::numeric_limits<long long>::max()));
  r.sample_rotation = t->get_bool("sample_rotation", r.sample_rotation);
  t->finish();
}

void read_run(ConfigTable& root, RunConfig& r) {
  auto t = root.table("run");
  if (!t) return;
  r.methods = t->get_strings("methods", r.methods);
  r.ray_types_explicit = t->has("ray_types");
  std::vector<std::string> default_types;
  for (RayType type : r.ray_types) default_types.emplace_back(ray_type_name(type));
  const std::vector<std::string> ray_types = t->get_strings("ray_types", default_types);
  r.frame_path = t->get_bool("frame_path", r.frame_path);
  r.validate = t->get_bool("validate", r.validate);
  r.images = t->get_bool("images", r.images);
  r.image_frames = t->get_ints("image_frames", r.image_frames);
  r.deep_reference = t->get_bool("deep_reference", r.deep_reference);
  r.reference_depth = int(t->get_int("reference_depth", r.reference_depth, 0, 16));
  r.reference_samples = int(t->get_int("reference_samples", r.reference_samples, 0, 4096));
  r.memory_check = t->get_bool("memory_check", r.memory_check);
  r.setup_tracer = t->get_choice("setup_tracer", r.setup_tracer, reference_caster_names());
  t->finish();
  if (r.methods.empty()) t->fail("methods", "must name at least one method");
  for (const auto& m : r.methods)
    if (!contains(method_names(), m))
      t->fail("methods", fmt::format("unknown method '{}' (known: {})", m, fmt::join(method_names(), ", ")));
  if (ray_types.empty() && !r.frame_path)
    t->fail("ray_types", "must name at least one ray type (or set run.frame_path = true)");
  r.ray_types.clear();
  for (const auto& n : ray_types) {
    if (n == "frame")
      t->fail("ray_types", "'frame' is not a ray type: for the OQ method's whole frame set run.frame_path = true");
    const std::optional<RayType> type = ray_type_from_name(n);
    if (!type)
      t->fail("ray_types", fmt::format("unknown ray type '{}' (known: {})", n, fmt::join(ray_type_names(), ", ")));
    r.ray_types.push_back(*type);
  }
}

void read_reference(ConfigTable& root, ReferenceOptions& r) {
  auto t = root.table("reference");
  if (!t) return;
  r.embree_robust = t->get_bool("embree_robust", r.embree_robust);
  r.truth_bvh.max_leaf_triangles =
      int(t->get_int("truth_max_leaf_triangles", r.truth_bvh.max_leaf_triangles, 1, 1 << 20));
  r.embree_isa = t->get_choice("embree_isa", r.embree_isa, embree_isa_names());
  r.gl_max_leaf_triangles = int(t->get_int("gl_max_leaf_triangles", r.gl_max_leaf_triangles, 0, 1 << 20));
  r.gl_count_work = t->get_bool("gl_count_work", r.gl_count_work);
  t->finish();
  if (!cpu_supports_embree_isa(r.embree_isa))
    t->fail("embree_isa", fmt::format("this CPU does not run Embree's '{}' kernels (it runs up to '{}')", r.embree_isa,
                                      cpu_embree_isa()));
}

// [camera], [shading], [oq] and [gl], read from copies of their tables (positions from the
// document's SourcePositions), as every error about them has always named its line.
void read_copied_sections(const toml::table& doc, BenchConfig& c) {
  const auto reader = [&](const toml::table& copy, const char* name) {
    return ConfigTable(copy, name, c.file, c.positions.get());
  };
  const toml::table oq = section_of(doc, "oq"), gl = section_of(doc, "gl");
  ConfigTable oq_reader = reader(oq, "oq"), gl_reader = reader(gl, "gl");
  c.oq = parse_oq_config(&oq_reader, &gl_reader);
  const toml::table camera = section_of(doc, "camera");
  ConfigTable camera_reader = reader(camera, "camera");
  c.camera = parse_camera_spec(camera_reader);
  const toml::table shading = section_of(doc, "shading");
  ConfigTable shading_reader = reader(shading, "shading");
  c.shading = parse_shading_config(shading_reader);
}

BenchConfig resolve(toml::table doc, const std::string& file, const fs::path& base_dir, const fs::path& scenes_dir) {
  BenchConfig c;
  c.file = file;
  c.name = file == "<builtin>" ? "default" : file_stem_name(file);
  if (const std::string why = path_name_problem(c.name); !why.empty())
    throw InputError(
        fmt::format("{}: the file's name gives the config name '{}', which {}: it names the run's "
                    "folder; rename the file",
                    file, printable_name(c.name), why));
  c.input = doc;
  c.positions = std::make_shared<const SourcePositions>(source_positions(doc));
  ConfigTable root(doc, "", file);
  for (const auto& [k, v] : doc) {
    if (!contains(kSections, k.str()))
      root.fail(k.str(), fmt::format("unknown section (known: {})", fmt::join(kSections, ", ")));
    if (!v.is_table()) root.fail(k.str(), "expected a table ([" + std::string(k.str()) + "])");
  }
  read_scene(root, base_dir, scenes_dir, c);
  read_render(root, c.render);
  read_run(root, c.run);
  read_reference(root, c.reference);
  read_copied_sections(doc, c);
  return c;
}

}  // namespace

toml::table section_as_given(const BenchConfig& config, std::string_view section) {
  return section_of(config.input, section);
}

BenchConfig load_config(const fs::path& file, const std::vector<std::string>& overrides, const fs::path& scenes_dir) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(fmt::format("{}: cannot read the config file: {}", file.string(), ec.message()));
  if (fs::is_directory(status)) throw InputError(fmt::format("{}: is a directory, not a config file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the config file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table doc = parse_document(ss.str(), file.string());
  for (const auto& o : overrides) apply_override(doc, o);
  return resolve(std::move(doc), file.string(), fs::absolute(file).parent_path(), scenes_dir);
}

std::vector<std::string> config_keys() {
  toml::table doc;
  for (const std::string& s : kSections) doc.insert(s, toml::table{});
  resolve(std::move(doc), "<builtin>", fs::current_path(), {});
  std::vector<std::string> keys;
  for (const std::string& k : config_keys_asked())
    if (k.find('.') != std::string::npos) keys.push_back(k);
  return keys;
}

BenchConfig default_config(const std::vector<std::string>& overrides, const fs::path& scenes_dir) {
  // The embedded default run: configs/default.toml written out (10 frames of the room's view).
  toml::table doc{{"camera", toml::table{{"frames", 10}}}};
  for (const auto& o : overrides) apply_override(doc, o);
  return resolve(std::move(doc), "<builtin>", fs::current_path(), scenes_dir);
}

}  // namespace oqbench
