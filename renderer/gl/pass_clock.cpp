#include "renderer/gl/pass_clock.hpp"

#include "renderer/gl/gl_error.hpp"

#include <fmt/format.h>

namespace oqbench {

const char* pass_clock_name(PassClockKind kind) {
  return kind == PassClockKind::timer_query ? "timer_query" : "cpu_finish";
}

PassClockKind choose_pass_clock(const GlContextInfo& info) {
  return info.timer_queries_trustworthy ? PassClockKind::timer_query : PassClockKind::cpu_finish;
}

PassClock::PassClock(PassClockKind kind) : kind_(kind) {}

void PassClock::begin(std::string_view pass) {
  if (open_)
    throw GlError(fmt::format("PassClock: pass '{}' begun while '{}' is open (passes do not nest)", pass, open_pass_));
  open_ = true;
  open_pass_ = std::string(pass);
  if (kind_ == PassClockKind::timer_query) {
    open_query_ = timers_.begin_new();
  } else {
    glFinish();  // earlier work must not be charged to this pass
    open_since_.restart();
  }
}

void PassClock::end() {
  if (!open_) throw GlError("PassClock: end() without an open pass");
  if (kind_ == PassClockKind::timer_query) {
    timers_.end();
    pending_.emplace_back(open_pass_, open_query_);
  } else {
    glFinish();
    ms_[open_pass_] += open_since_.ms();
  }
  open_ = false;
}

std::map<std::string, double> PassClock::pass_ms() {
  for (const auto& [pass, query] : pending_) {
    ms_[pass] += static_cast<double>(GlQueryPool::result(query)) * 1e-6;  // ns -> ms
    timers_.release(query);
  }
  pending_.clear();
  return ms_;
}

void PassClock::report(FrameStats& stats) {
  for (const auto& [pass, ms] : pass_ms()) stats.pass_ms[pass] += ms;
  stats.clock = clock_name();
  reset();
}

void PassClock::reset() {
  if (open_) throw GlError(fmt::format("PassClock: reset while pass '{}' is open", open_pass_));
  for (const auto& [pass, query] : pending_) timers_.release(query);
  pending_.clear();
  ms_.clear();
}

}  // namespace oqbench
