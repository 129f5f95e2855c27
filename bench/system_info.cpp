#include "bench/system_info.hpp"

#include <sys/resource.h>

#include "oq_build_info.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <thread>

namespace oqbench {

namespace {
std::string proc_field(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) {
      auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string v = line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  }
  return {};
}
}  // namespace

SystemInfo system_info() {
  SystemInfo s;
  s.cpu_model = proc_field("/proc/cpuinfo", "model name");
  if (s.cpu_model.empty()) s.cpu_model = "unknown";
  s.hardware_threads = std::thread::hardware_concurrency();
  const std::string mem = proc_field("/proc/meminfo", "MemTotal");
  if (!mem.empty()) s.memory_gib = std::stod(mem) / (1024.0 * 1024.0);
  utsname u{};
  if (uname(&u) == 0) s.os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) s.hostname = host;
  s.git_revision = OQ_GIT_REVISION;
  s.git_dirty = OQ_GIT_DIRTY;
  s.compiler = OQ_COMPILER;
  s.build_type = OQ_BUILD_TYPE;
  return s;
}

double peak_rss_bytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return double(u.ru_maxrss) * 1024.0;  // KiB on Linux
}

}  // namespace oqbench
