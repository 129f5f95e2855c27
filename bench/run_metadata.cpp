#include "bench/run_metadata.hpp"

#include <unistd.h>

#include "bench/csv_schema.hpp"
#include "bench/json_file.hpp"
#include "bench/system_info.hpp"
#include "reference/embree_device.hpp"
#include "reference/reference_casters.hpp"

#include <ctime>

namespace oqbench {

namespace {
toml::array vec3(const glm::vec3& v) { return toml::array{as_written(v.x), as_written(v.y), as_written(v.z)}; }
toml::array strings(const std::vector<std::string>& v) {
  toml::array a;
  for (const auto& s : v) a.push_back(s);
  return a;
}
toml::array ray_type_strings(const std::vector<RayType>& v) {
  toml::array a;
  for (RayType t : v) a.push_back(std::string(ray_type_name(t)));
  return a;
}
std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
// [shading] as the run uses it: every key with its value, the material overrides as given.
toml::table resolved_shading(const BenchConfig& c) {
  toml::table t{{"environment", vec3(c.shading.environment)},
                {"min_throughput", as_written(c.shading.min_throughput)},
                {"refraction", c.shading.refract_exits ? "front_and_back" : "front_only"}};
  const toml::table given = section_as_given(c, "shading");
  if (const toml::node* m = given.get("materials")) t.insert("materials", *m);
  return t;
}
}  // namespace

toml::table resolved_config(const BenchConfig& c) {
  toml::table scene{{"path", c.scene.path},
                    {"resolved", c.scene.resolved.string()},
                    {"name", c.scene.name},
                    {"object_triangles", c.scene.object_triangles}};
  if (c.scene.light) scene.insert("light", vec3(*c.scene.light));
  toml::table render{{"width", c.render.width},
                     {"height", c.render.height},
                     {"max_depth", c.render.max_depth},
                     {"ray_offset_scale", as_written(c.render.ray_offset_scale)},
                     {"resolution_scale", c.render.resolution_scale},
                     {"reconstruction", reconstruction_name(c.render.reconstruction)},
                     {"ao_samples", c.render.ao_samples},
                     {"diffuse_samples", c.render.diffuse_samples},
                     {"sample_seed", std::int64_t(c.render.sample_seed)},
                     {"sample_rotation", c.render.sample_rotation}};
  // Unset: a tenth of the scene's diagonal, resolved in ray_plan.ray_types.ao.radius.
  if (c.render.ao_radius) render.insert("ao_radius", *c.render.ao_radius);
  toml::array frames;
  for (long long f : c.run.image_frames) frames.push_back(int64_t(f));
  return toml::table{{"file", c.file},
                     {"scene", scene},
                     {"render", render},
                     {"shading", resolved_shading(c)},
                     {"run", toml::table{{"methods", strings(c.run.methods)},
                                         {"ray_types", ray_type_strings(c.run.ray_types)},
                                         {"ray_types_explicit", c.run.ray_types_explicit},
                                         {"frame_path", c.run.frame_path},
                                         {"validate", c.run.validate},
                                         {"images", c.run.images},
                                         {"image_frames", frames},
                                         {"deep_reference", c.run.deep_reference},
                                         {"reference_depth", c.run.reference_depth},
                                         {"reference_samples", c.run.reference_samples},
                                         {"setup_tracer", c.run.setup_tracer}}},
                     {"reference", toml::table{{"embree_robust", c.reference.embree_robust},
                                               {"embree_isa", c.reference.embree_isa},
                                               {"truth_max_leaf_triangles", c.reference.truth_bvh.max_leaf_triangles},
                                               {"gl_max_leaf_triangles", c.reference.gl_max_leaf_triangles},
                                               {"gl_count_work", c.reference.gl_count_work}}},
                     {"camera", section_as_given(c, "camera")},
                     {"oq", section_as_given(c, "oq")},
                     {"gl", section_as_given(c, "gl")},
                     {"input", c.input}};
}

RunMetadata::RunMetadata(const BenchConfig& config, const Scene& scene, const SceneStats& stats, const glm::vec3& light,
                         const std::vector<std::string>& command_line) {
  const SystemInfo sys = system_info();
  doc_.insert("oqbench", toml::table{{"git_revision", sys.git_revision},
                                     {"git_dirty", sys.git_dirty},
                                     {"compiler", sys.compiler},
                                     {"build_type", sys.build_type},
                                     {"command_line", strings(command_line)}});
  doc_.insert("machine", toml::table{{"cpu_model", sys.cpu_model},
                                     {"hardware_threads", int64_t(sys.hardware_threads)},
                                     {"memory_gib", sys.memory_gib},
                                     {"os", sys.os},
                                     {"hostname", sys.hostname}});
  const RTCDevice device = embree_device(config.reference.embree_isa);
  toml::array native;
  for (int w : {1, 4, 8, 16})
    if (embree_native_width(device, w)) native.push_back(w);
  doc_.insert("libraries", toml::table{{"embree", embree_version()},
                                       {"embree_isa", config.reference.embree_isa},
                                       {"embree_isa_used", resolved_embree_isa(config.reference.embree_isa)},
                                       {"embree_cpu_isa", cpu_embree_isa()},
                                       {"embree_native_packet_widths", native}});
  doc_.insert("config", resolved_config(config));
  doc_.insert("scene", toml::table{{"name", scene.name},
                                   {"source", scene.source},
                                   {"triangles", int64_t(stats.triangles)},
                                   {"degenerate_triangles", int64_t(stats.degenerate_triangles)},
                                   {"source_vertices", int64_t(stats.vertices)},
                                   {"materials", int64_t(stats.materials)},
                                   {"has_vertex_normals", stats.has_vertex_normals},
                                   {"bounds_min", vec3(stats.bounds.lo)},
                                   {"bounds_max", vec3(stats.bounds.hi)},
                                   {"light", vec3(light)},
                                   {"warnings", strings(scene.warnings)}});
  doc_.insert("csv_columns", strings(csv_columns()));
  doc_.insert("methods", toml::table{});
  doc_.insert("summary", toml::array{});
  doc_.insert("started_utc", utc_now());
  // Who writes it, so that a killed run (its process gone) can be told from a running one.
  doc_.insert("process", toml::table{{"pid", int64_t(getpid())}, {"host", sys.hostname}});
}

void RunMetadata::set_invocation(const std::string& config_file, const std::vector<std::string>& overrides,
                                 const std::string& scenes_dir) {
  doc_.insert_or_assign("invocation",
                        toml::table{{"config", config_file}, {"set", strings(overrides)}, {"scenes", scenes_dir}});
}

void RunMetadata::add_resume(int frames_kept) {
  if (!doc_.contains("resumed")) doc_.insert("resumed", toml::array{});
  doc_["resumed"].as_array()->push_back(toml::table{{"utc", utc_now()}, {"frames_kept", frames_kept}});
}

void RunMetadata::set_status(const std::string& status, int frames_done, int frames_planned) {
  doc_.insert_or_assign("status", status);
  doc_.insert_or_assign("frames_done", frames_done);
  doc_.insert_or_assign("frames_planned", frames_planned);
  doc_.insert_or_assign("updated_utc", utc_now());
}

void RunMetadata::set_failed(const std::string& error, int frames_done, int frames_planned) {
  set_status("failed", frames_done, frames_planned);
  doc_.insert_or_assign("error", error);
}

void RunMetadata::add_method(const std::string& name, double build_ms, const std::map<std::string, double>& build_info,
                             const std::map<std::string, std::string>& description) {
  toml::table m{{"build_ms", build_ms}};
  toml::table info;
  for (const auto& [k, v] : build_info) info.insert(k, v);
  m.insert("build_info", info);
  toml::table desc;
  for (const auto& [k, v] : description) desc.insert(k, v);
  m.insert("description", desc);
  doc_["methods"].as_table()->insert_or_assign(name, m);
}

void RunMetadata::set_ray_plan(const toml::table& plan) { doc_.insert_or_assign("ray_plan", plan); }

void RunMetadata::set_method_memory(const std::string& name, const std::map<std::string, double>& memory) {
  toml::table* m = doc_["methods"][name].as_table();
  if (!m || memory.empty()) return;
  toml::table t;
  for (const auto& [k, v] : memory) t.insert(k, v);
  m->insert_or_assign("memory", t);
}

void RunMetadata::set_memory_estimate(const MemoryEstimate& e, const std::optional<AvailableMemory>& available) {
  toml::table t{{"bytes", double(e.total_bytes)},       {"base_bytes", double(e.base_bytes)},
                {"scene_bytes", double(e.scene_bytes)}, {"pixel_bytes", double(e.pixel_bytes)},
                {"secondary_sets", e.secondary_sets},   {"sampled_sets", e.sampled_sets}};
  if (available) {
    t.insert("available_bytes", double(available->bytes));
    t.insert("available_source", available->source);
  }
  doc_.insert_or_assign("memory_estimate", t);
}

void RunMetadata::set_peak_rss(double bytes) { doc_.insert_or_assign("peak_rss_bytes", bytes); }

void RunMetadata::add_summary(const std::string& method, const std::string& ray_type, int bounce, std::uint64_t rays,
                              double cast_ms, int frames, std::optional<double> min_agreement) {
  toml::table s{{"method", method},
                {"ray_type", ray_type},
                {"bounce", bounce},
                {"frames", frames},
                {"rays", int64_t(rays)},
                {"cast_ms", cast_ms},
                {"mrays_s", cast_ms > 0 ? double(rays) / (cast_ms * 1e3) : 0.0}};
  if (min_agreement) s.insert("min_agreement", *min_agreement);
  doc_["summary"].as_array()->push_back(s);
}

}  // namespace oqbench
