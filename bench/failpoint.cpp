#include "bench/failpoint.hpp"

#include <csignal>
#include <cstdlib>
#include <string>

namespace oqbench {

namespace {
struct Armed {
  std::string name;  // empty: no failpoint
  long hit = 1;      // the pass that kills
  long passes = 0;
};

Armed& armed() {
  static Armed a = [] {
    Armed r;
    const char* v = std::getenv("OQBENCH_FAILPOINT");
    if (!v || !*v) return r;
    const std::string s(v);
    const auto colon = s.find(':');
    r.name = s.substr(0, colon);
    if (colon != std::string::npos) r.hit = std::max(1L, std::strtol(s.c_str() + colon + 1, nullptr, 10));
    return r;
  }();
  return a;
}
}  // namespace

void failpoint(std::string_view name) {
  Armed& a = armed();
  if (a.name.empty() || a.name != name) return;
  if (++a.passes == a.hit) std::raise(SIGKILL);
}

}  // namespace oqbench
