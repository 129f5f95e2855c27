#pragma once
// What one method reports for one frame and ray type. Named pass times and counters map onto fixed
// CSV columns (bench/csv_schema.hpp lists every name; an unknown name is a programming error).
#include <cstdint>
#include <map>
#include <string>

namespace oqbench {

struct FrameStats {
  // Ray-casting time in ms as measured by the method itself (< 0: let the harness use the wall
  // time around the call). Excludes BVH builds and image output.
  double cast_ms = -1.0;
  // Which clock measured the times: "cpu_wall" (CPU tracers), "timer_query" (GL timer queries on
  // a GPU) or "cpu_finish" (CPU clock after glFinish, on llvmpipe whose timer queries are wrong).
  std::string clock = "cpu_wall";
  std::map<std::string, double> pass_ms;          // e.g. "gbuffer", "query", ...
  std::map<std::string, std::uint64_t> counters;  // e.g. "box_tests", "tri_tests", "queries"
  // The most bytes its GPU objects held during the call (< 0: it holds none; the CSV's
  // gpu_peak_bytes).
  std::int64_t gpu_peak_bytes = -1;

  void add(const std::string& counter, std::uint64_t n) { counters[counter] += n; }
};

}  // namespace oqbench
