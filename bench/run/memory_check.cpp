#include "bench/run/memory_check.hpp"

#include "renderer/core/contains.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <string>

namespace oqbench {

namespace {
SampledMemory sampled_memory(const BenchConfig& config, const RunSetup& setup) {
  SampledMemory m;
  if (setup.reference)
    m.reference_sets = setup.reference->sampled.ao_samples + setup.reference->sampled.diffuse_samples;
  m.oq = contains(config.run.methods, "oq");
  return m;
}
}  // namespace

MemoryCheck check_run_memory(const BenchConfig& config, const RunSetup& setup) {
  const std::size_t methods = config.run.methods.size() + (config.run.validate ? 1 : 0);
  MemoryCheck m;
  m.estimate = estimate_run_memory(setup.scene.triangle_count(), setup.full.width, setup.full.height, setup.plan,
                                   methods, sampled_memory(config, setup));
  m.available = available_memory();
  if (!config.run.memory_check || !m.available || m.estimate.total_bytes <= m.available->bytes) return m;
  const auto gib = [](std::uint64_t b) { return double(b) / double(1ull << 30); };
  const int sampled = m.estimate.sampled_sets;
  throw InputError(fmt::format(
      "{}: the run needs about {:.1f} GiB ({:.1f} GiB for {} triangles, {:.1f} GiB for {}x{} pixels with {} "
      "reflection/refraction levels{}), more than the {:.1f} GiB available ({}); lower render.width and "
      "render.height, scene.object_triangles, run.ray_types{} or render.max_depth, or set run.memory_check = false",
      config_location(config.file, config.positions.get(), "run"), gib(m.estimate.total_bytes),
      gib(m.estimate.scene_bytes), setup.scene.triangle_count(), gib(m.estimate.pixel_bytes), setup.full.width,
      setup.full.height, m.estimate.secondary_sets,
      sampled > 0 ? fmt::format(" and {} AO/diffuse sample sets", sampled) : std::string(), gib(m.available->bytes),
      m.available->source, sampled > 0 ? ", render.ao_samples, render.diffuse_samples" : ""));
}

}  // namespace oqbench
