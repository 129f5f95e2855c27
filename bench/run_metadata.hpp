#pragma once
// run.json: what a reader needs to trust and reproduce a run — git revision, machine, library
// versions, the full resolved config, scene statistics, per-method build facts, status.
#include "bench/config.hpp"
#include "bench/memory_estimate.hpp"
#include "renderer/core/scene.hpp"

#include <toml++/toml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace oqbench {

class RunMetadata {
 public:
  RunMetadata(const BenchConfig& config, const Scene& scene, const SceneStats& stats, const glm::vec3& light,
              const std::vector<std::string>& command_line);
  void set_status(const std::string& status, int frames_done, int frames_planned);
  // Status "failed" and the error message ("error"), for a run that threw.
  void set_failed(const std::string& error, int frames_done, int frames_planned);
  void add_method(const std::string& name, double build_ms, const std::map<std::string, double>& build_info,
                  const std::map<std::string, std::string>& description);
  void set_ray_plan(const toml::table& plan);
  // A method's memory (RayCaster::memory_info: its GPU bytes by pool), replaced at every call.
  void set_method_memory(const std::string& name, const std::map<std::string, double>& memory);
  // "memory_estimate": {bytes, base_bytes, scene_bytes, pixel_bytes, secondary_sets, available_bytes,
  // available_source} (bench/memory_estimate.hpp), to hold against peak_rss_bytes.
  void set_memory_estimate(const MemoryEstimate& estimate, const std::optional<AvailableMemory>& available);
  // The process's peak resident set size ("peak_rss_bytes").
  void set_peak_rss(double bytes);
  // How the run was started ("invocation": config file, --set, --scenes; what --resume reads).
  void set_invocation(const std::string& config_file, const std::vector<std::string>& overrides,
                      const std::string& scenes_dir);
  // A resume of this run: when, and the frames it kept ("resumed", one entry per resume).
  void add_resume(int frames_kept);
  void add_summary(const std::string& method, const std::string& ray_type, int bounce, std::uint64_t rays,
                   double cast_ms, int frames, std::optional<double> min_agreement);
  const toml::table& document() const { return doc_; }

 private:
  toml::table doc_;
};

// The config with every default filled in (the "resolved" config of run.json).
toml::table resolved_config(const BenchConfig& config);

}  // namespace oqbench
