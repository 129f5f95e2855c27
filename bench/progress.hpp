#pragma once
// A one-line progress report with ETA on stderr, only when stderr is a terminal.
#include <chrono>
#include <string>

namespace oqbench {

class Progress {
 public:
  Progress(int total_frames, bool enabled);
  void update(int frames_done, const std::string& what);
  void finish();

 private:
  int total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

bool stderr_is_terminal();

}  // namespace oqbench
