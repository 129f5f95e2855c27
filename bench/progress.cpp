#include "bench/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace oqbench {

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(int total_frames, bool enabled)
    : total_(total_frames), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

void Progress::update(int done, const std::string& what) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string eta = "--:--";
  if (done > 0) {
    const int s = int(elapsed / done * (total_ - done) + 0.5);
    eta = fmt::format("{:02d}:{:02d}", s / 60, s % 60);
  }
  fmt::print(stderr, "\r\033[2K[{}/{}] {}  ETA {}", done, total_, what, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) fmt::print(stderr, "\r\033[2K");
  drawn_ = false;
}

}  // namespace oqbench
