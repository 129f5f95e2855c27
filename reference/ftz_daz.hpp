#pragma once
// Flush-to-zero / denormals-are-zero for the Embree tracers, as Embree asks of every thread that
// traces (denormal arithmetic in its kernels is very slow). The modes are on only in the tracing
// tasks, so code running later on the same threads (the harness, the double-precision ground
// truth, other TBB work) keeps IEEE behaviour.
//
// How: every task body of the tracers' parallel_for sets the modes on entry and restores the
// thread's previous MXCSR on exit (an FtzDazScope per task: two MXCSR writes per tile range).
// Two approaches that look tidier leak or fail with oneTBB 2021: a task_scheduler_observer that
// sets MXCSR when a thread enters an arena, and a task_group_context that captured FTZ/DAZ
// (capture_fp_settings). oneTBB applies a context's settings only when a task of such a context
// starts and restores the thread's own only when the thread leaves its dispatch loop, so a worker
// keeps FTZ/DAZ for the plain tasks it runs next (tested in tests/reference/ftz_daz_test.cpp).
#include <tbb/parallel_for.h>

namespace oqbench {

// The MXCSR FTZ and DAZ bits of the calling thread are both set.
bool ftz_daz_enabled();

// Sets FTZ and DAZ on the calling thread for the scope's lifetime, then restores the old MXCSR.
class FtzDazScope {
 public:
  FtzDazScope();
  ~FtzDazScope();
  FtzDazScope(const FtzDazScope&) = delete;
  FtzDazScope& operator=(const FtzDazScope&) = delete;

 private:
  unsigned int saved_;
};

// tbb::parallel_for(range, body) with FTZ/DAZ in every task and nowhere else.
template <typename Range, typename Body>
void parallel_for_ftz_daz(const Range& range, const Body& body) {
  tbb::parallel_for(range, [&body](const Range& part) {
    FtzDazScope scope;
    body(part);
  });
}

}  // namespace oqbench
