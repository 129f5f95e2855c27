#include "bench/memory_estimate.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace oqbench {
namespace {

// Measured on the default room (peak resident set of runs of 1 frame at 640x480 and 1280x960, and
// of 100k and 400k object triangles, Mesa llvmpipe, 2026-12-15): the slopes of peak_rss_bytes.
constexpr std::uint64_t kBaseBytes = 256ull << 20;  // an empty run: libraries, TBB, the GL driver
constexpr std::uint64_t kBytesPerTriangle = 520;    // scene + our BVH + the truth's + Embree's
constexpr std::uint64_t kBytesPerPixel = 190;       // camera rays: rays, hits, G-buffer, images
constexpr std::uint64_t kShadowBytesPerPixel = 45;  // shadow rays from the camera rays' hits
constexpr std::uint64_t kMethodBytesPerPixel = 30;  // each further method's hits and images
// Reflection and refraction: the ray tree's sets (and the deep reference's) grow with the square
// of the bounce levels cast (3 levels: 770 bytes a pixel; 6: 3,050).
constexpr std::uint64_t kSecondaryBytesPerPixel = 85;  // times levels squared
// AO and diffuse rays: each sample's set holds a ray per pixel (32 bytes) and every method's
// answers on it (a byte per AO ray, a 16-byte hit per diffuse ray). Sibenik at 1024x768 with 32 +
// 32 samples and three CPU methods peaked at 3.03 GiB; this gives 3.58 GiB.
constexpr std::uint64_t kSampledRayBytesPerPixel = 32;
constexpr std::uint64_t kAoAnswerBytesPerPixel = 1;        // per method
constexpr std::uint64_t kDiffuseAnswerBytesPerPixel = 16;  // per method
// The OQ method's hit target (RGBA32UI) and depth (32F) per set; a reference set: truth's ray and
// at most a hit.
constexpr std::uint64_t kOqSetBytesPerPixel = 20;
constexpr std::uint64_t kReferenceSetBytesPerPixel = kSampledRayBytesPerPixel + kDiffuseAnswerBytesPerPixel;

std::uint64_t read_u64(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return 0;
  try {
    return std::stoull(word);
  } catch (...) {
    return 0;
  }
}

// VmRSS of /proc/self/status, or 0.
std::uint64_t own_resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      std::uint64_t kib = 0;
      fields >> kib;
      return kib << 10;
    }
  return 0;
}

// A key's value in a cgroup's memory.stat, or 0.
std::uint64_t stat_value(const std::string& file, const std::string& wanted) {
  std::ifstream in(file);
  std::string key;
  std::uint64_t value = 0;
  while (in >> key >> value)
    if (key == wanted) return value;
  return 0;
}

// The memory limit of this process's cgroup and its usage less reclaimable page cache (inactive
// files, as container runtimes count it): cgroup v2 (memory.max) or v1 (memory.limit_in_bytes).
// nullopt without a limit.
struct CgroupMemory {
  std::uint64_t limit = 0, used = 0;
  std::string where;
};
std::optional<CgroupMemory> own_cgroup_memory() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    std::string dir, limit_file, usage_file, inactive_key;
    if (controllers.empty() && line.rfind("0::", 0) == 0) {
      dir = "/sys/fs/cgroup" + path;
      limit_file = "memory.max", usage_file = "memory.current", inactive_key = "inactive_file";
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      dir = "/sys/fs/cgroup/memory" + path;
      limit_file = "memory.limit_in_bytes", usage_file = "memory.usage_in_bytes", inactive_key = "total_inactive_file";
    } else {
      continue;
    }
    const std::uint64_t limit = read_u64(dir + "/" + limit_file);
    if (limit == 0 || limit >= (1ull << 60)) continue;  // "max", or v1's "no limit"
    const std::uint64_t used = read_u64(dir + "/" + usage_file),
                        inactive = stat_value(dir + "/memory.stat", inactive_key);
    return CgroupMemory{limit, used > inactive ? used - inactive : 0, dir + "/" + limit_file};
  }
  return std::nullopt;
}

}  // namespace

MemoryEstimate estimate_run_memory(std::size_t triangles, int width, int height, const RayPlan& plan,
                                   std::size_t methods, const SampledMemory& sampled) {
  MemoryEstimate e;
  const auto levels = [&](RayType t) {
    return plan.runs(t) ? plan.at(t).last_bounce - plan.at(t).first_bounce + 1 : 0;
  };
  e.secondary_sets = levels(RayType::reflection) + levels(RayType::refraction);
  const std::uint64_t per_pixel = kBytesPerPixel + (plan.runs(RayType::shadow) ? kShadowBytesPerPixel : 0) +
                                  kMethodBytesPerPixel * (methods > 1 ? methods - 1 : 0) +
                                  kSecondaryBytesPerPixel * std::uint64_t(e.secondary_sets) * e.secondary_sets;
  const std::uint64_t ao = std::uint64_t(plan.at(RayType::ao).samples),
                      diffuse = std::uint64_t(plan.at(RayType::diffuse).samples);
  e.sampled_sets = int(ao + diffuse);
  const std::uint64_t sampled_per_pixel =
      ao * (kSampledRayBytesPerPixel + kAoAnswerBytesPerPixel * methods) +
      diffuse * (kSampledRayBytesPerPixel + kDiffuseAnswerBytesPerPixel * methods) +
      (sampled.oq ? (ao + diffuse) * kOqSetBytesPerPixel : 0) +
      std::uint64_t(std::max(sampled.reference_sets, 0)) * kReferenceSetBytesPerPixel;
  e.base_bytes = kBaseBytes;
  e.scene_bytes = kBytesPerTriangle * triangles;
  e.pixel_bytes =
      (per_pixel + sampled_per_pixel) * std::uint64_t(std::max(width, 0)) * std::uint64_t(std::max(height, 0));
  e.total_bytes = e.base_bytes + e.scene_bytes + e.pixel_bytes;
  return e;
}

std::optional<AvailableMemory> available_memory() {
  std::optional<AvailableMemory> best;
  const std::uint64_t own = own_resident_bytes();
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  while (meminfo >> key >> kib) {
    meminfo.ignore(64, '\n');
    if (key == "MemAvailable:") {
      best = AvailableMemory{(kib << 10) + own, "MemAvailable in /proc/meminfo"};
      break;
    }
  }
  if (const auto cg = own_cgroup_memory()) {
    const std::uint64_t left = (cg->limit > cg->used ? cg->limit - cg->used : 0) + own;
    if (!best || left < best->bytes) best = AvailableMemory{left, "the cgroup limit " + cg->where};
  }
  return best;
}

}  // namespace oqbench
