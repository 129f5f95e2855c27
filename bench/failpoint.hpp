#pragma once
// Failpoints for the kill and stop tests (docs/reliability.md): with OQBENCH_FAILPOINT=NAME,
// NAME:N or NAME:N:ACTION in the environment, the N-th (default: first) time the run passes the
// point NAME, the process does ACTION there, so that a test stops a run at a known frame instead of
// racing the clock. Without the variable a failpoint is one comparison. The actions:
//   kill          (the default) it sends itself SIGKILL, as an out-of-memory kill or `kill -9` would
//   int           it sends itself SIGINT, as Ctrl-C would: the run stops after the frame in flight
//   term-parent   it sends its parent SIGTERM (a sweep's stop), then waits until a stop request
//                 reaches it (`stop`, set by its own SIGINT/SIGTERM handler; at most 60 s)
// The points:
//   frame          the start of a frame, before it casts anything
//   csv-write      a frame's rows built, before they reach frames.csv
//   run-json-tmp   run.json's new contents written to run.json.tmp, before the rename
//   image          an image written to its temporary file, before the rename
#include <atomic>
#include <string_view>

namespace oqbench {

// `stop`: the run's stop request, which the term-parent action waits for (nullptr: it does not wait).
void failpoint(std::string_view name, const std::atomic<bool>* stop = nullptr);

}  // namespace oqbench
