#include "bench/failpoint.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <string>
#include <thread>

#include <unistd.h>

namespace oqbench {

namespace {
enum class Action { kill, interrupt, term_parent };

struct Armed {
  std::string name;  // empty: no failpoint
  long hit = 1;      // the pass that acts
  Action action = Action::kill;
  long passes = 0;
};

// OQBENCH_FAILPOINT=NAME[:N[:ACTION]]; an action it does not know disarms it (a test's typo
// then fails the test's own assertions instead of killing a run it did not mean to).
Armed& armed() {
  static Armed a = [] {
    Armed r;
    const char* v = std::getenv("OQBENCH_FAILPOINT");
    if (!v || !*v) return r;
    const std::string s(v);
    const auto colon = s.find(':');
    r.name = s.substr(0, colon);
    if (colon == std::string::npos) return r;
    r.hit = std::max(1L, std::strtol(s.c_str() + colon + 1, nullptr, 10));
    const auto second = s.find(':', colon + 1);
    if (second == std::string::npos) return r;
    const std::string action = s.substr(second + 1);
    if (action == "int")
      r.action = Action::interrupt;
    else if (action == "term-parent")
      r.action = Action::term_parent;
    else if (action != "kill")
      r.name.clear();
    return r;
  }();
  return a;
}

void wait_for(const std::atomic<bool>* stop) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (stop && !stop->load() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}
}  // namespace

void failpoint(std::string_view name, const std::atomic<bool>* stop) {
  Armed& a = armed();
  if (a.name.empty() || a.name != name) return;
  if (++a.passes != a.hit) return;
  switch (a.action) {
    case Action::kill: std::raise(SIGKILL); break;
    case Action::interrupt: std::raise(SIGINT); break;
    case Action::term_parent:
      ::kill(::getppid(), SIGTERM);
      wait_for(stop);
      break;
  }
}

}  // namespace oqbench
