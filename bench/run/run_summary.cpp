#include "bench/run/run_summary.hpp"

#include <fmt/format.h>

#include <string>

namespace oqbench {

void print_summary(const RunTotals& totals, const std::vector<MethodState>& methods, const std::filesystem::path& csv) {
  fmt::print("\n{:<18} {:<14} {:>7} {:>12} {:>10} {:>10}\n", "method", "rays/bounce", "frames", "cast ms/frm",
             "MRays/s", "min agree");
  for (const auto& [key, t] : totals.by_key())
    fmt::print("{:<18} {:<14} {:>7} {:>12.2f} {:>10.2f} {:>10}\n", key.method,
               fmt::format("{}/{}", key.ray_type, key.bounce), t.frames, t.frames ? t.cast_ms / t.frames : 0.0,
               t.cast_ms > 0 ? double(t.rays) / (t.cast_ms * 1e3) : 0.0,
               t.validated ? fmt::format("{:.5f}", t.min_agreement) : std::string("-"));
  // A packet width Embree has no kernel for on this device is named, as `oqtools summarize` labels it.
  for (const auto& m : methods) {
    const auto d = m.caster->description();
    if (const auto it = d.find("embree_packets"); it != d.end() && it->second.find("emulated") != std::string::npos)
      fmt::print("{}: {} (Embree's {} kernels)\n", m.name, it->second, d.at("embree_isa_used"));
  }
  fmt::print("\nwrote {}\n", csv.string());
}

}  // namespace oqbench
