#pragma once
// The memory a run will need, estimated before it allocates its ray sets and BVHs, and the memory
// this process may use: a run whose estimate exceeds it is refused with an error (exit 2) instead of
// being killed by the kernel's out-of-memory killer part-way (run.memory_check = false runs it all
// the same). The model is linear in the scene's triangles and in pixels x ray sets, with constants
// measured on this project's runs (docs/reliability.md, "Memory"); run.json records the estimate
// next to the peak resident set it measured, and a test holds the two within a factor of two.
#include "renderer/plan/ray_plan.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace oqbench {

struct MemoryEstimate {
  std::uint64_t base_bytes = 0;   // the process, its libraries and the GL driver
  std::uint64_t scene_bytes = 0;  // the scene, its BVHs (ours and Embree's) per triangle
  std::uint64_t pixel_bytes = 0;  // ray sets, hits, G-buffer, images: per pixel and ray set
  std::uint64_t total_bytes = 0;  // the sum
  int secondary_sets = 0;         // reflection and refraction bounce levels cast
  int sampled_sets = 0;           // ao and diffuse sets cast (one per sample)
};

// What the AO and diffuse sets cost beyond the run's own rays and answers: a separate reference's
// sets (run.reference_samples; truth's rays and answers at the full resolution), and the OQ
// method's per-set targets (a pairing per sample: its hit and depth targets).
struct SampledMemory {
  int reference_sets = 0;
  bool oq = false;
};

// `methods`: how many methods the run casts with (truth included).
MemoryEstimate estimate_run_memory(std::size_t triangles, int width, int height, const RayPlan& plan,
                                   std::size_t methods, const SampledMemory& sampled = {});

struct AvailableMemory {
  std::uint64_t bytes = 0;
  std::string source;  // e.g. "MemAvailable in /proc/meminfo", "cgroup memory.max"
};

// What this process may hold in all: the lesser of /proc/meminfo's MemAvailable and the cgroup v2
// limit (memory.max) less the cgroup's usage, each plus what this process holds already (its
// resident set: the scene is loaded when the check runs). Address-space limits (ulimit -v) are
// not counted: the sanitizers, TBB and the GL driver reserve far more address space than they
// touch. nullopt when neither can be read.
std::optional<AvailableMemory> available_memory();

}  // namespace oqbench
