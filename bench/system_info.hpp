#pragma once
// Facts about the machine and the build for run.json.
#include <string>

namespace oqbench {

struct SystemInfo {
  std::string cpu_model;
  unsigned hardware_threads = 0;
  double memory_gib = 0.0;
  std::string os;  // uname: sysname release machine
  std::string hostname;
  std::string git_revision;  // of the source tree at build time
  bool git_dirty = false;
  std::string compiler;
  std::string build_type;
};

SystemInfo system_info();

// The process's peak resident set size so far, in bytes (getrusage's ru_maxrss).
double peak_rss_bytes();

}  // namespace oqbench
