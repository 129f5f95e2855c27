#pragma once
// Times the named passes of a frame on the GPU timeline. Two clocks, chosen from GlContextInfo:
//  - "timer_query": GL_TIME_ELAPSED queries around each pass (real GPUs); results are read when the
//    frame's times are collected, so timing does not stall the pipeline.
//  - "cpu_finish":  glFinish() at the start and end of each pass and the CPU's steady clock between
//    (software renderers, whose timer queries do not measure the rendering).
// Passes do not nest (GL_TIME_ELAPSED cannot), a pass may run several times per frame: its times
// add up. Pass names should be FrameStats pass_ms keys ("gbuffer", "query", ...).
#include "renderer/core/frame_stats.hpp"
#include "renderer/core/stopwatch.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_query_pool.hpp"

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace oqbench {

enum class PassClockKind { timer_query, cpu_finish };
const char* pass_clock_name(PassClockKind kind);  // "timer_query" / "cpu_finish"
// timer_query where info.timer_queries_trustworthy, else cpu_finish.
PassClockKind choose_pass_clock(const GlContextInfo& info);

class PassClock {
 public:
  explicit PassClock(const GlContextInfo& info) : PassClock(choose_pass_clock(info)) {}
  explicit PassClock(PassClockKind kind);

  PassClockKind kind() const { return kind_; }
  const char* clock_name() const { return pass_clock_name(kind_); }

  // Opens / closes a pass. Throws GlError when a pass is already open (begin) or none is (end).
  void begin(std::string_view pass);
  void end();

  // RAII form: `{ auto t = clock.scope("gbuffer"); ...draw... }`.
  class Scope {
   public:
    Scope(PassClock& clock, std::string_view pass) : clock_(&clock) { clock.begin(pass); }
    ~Scope() {
      if (clock_) clock_->end();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PassClock* clock_;
  };
  [[nodiscard]] Scope scope(std::string_view pass) { return Scope(*this, pass); }

  // Milliseconds per pass since the last reset (waits for outstanding timer queries).
  std::map<std::string, double> pass_ms();
  // Adds pass_ms() into stats.pass_ms (+=), sets stats.clock to clock_name(), then resets.
  void report(FrameStats& stats);
  void reset();

 private:
  PassClockKind kind_;
  GlQueryPool timers_{GL_TIME_ELAPSED};
  std::string open_pass_;
  bool open_ = false;
  GLuint open_query_ = 0;
  Stopwatch open_since_;                                 // the open pass, with the CPU clock
  std::vector<std::pair<std::string, GLuint>> pending_;  // timer queries not read yet
  std::map<std::string, double> ms_;
};

}  // namespace oqbench
