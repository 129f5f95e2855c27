#pragma once
// Failpoints for the kill tests (docs/reliability.md): with OQBENCH_FAILPOINT=NAME or NAME:N in
// the environment, the N-th (default: first) time the run passes the point NAME, the process sends
// itself SIGKILL, as an out-of-memory kill or `kill -9` would at that moment. Without the variable
// a failpoint is one comparison. The points:
//   frame          the start of a frame, before it casts anything
//   csv-write      a frame's rows built, before they reach frames.csv
//   run-json-tmp   run.json's new contents written to run.json.tmp, before the rename
//   image          an image written to its temporary file, before the rename
#include <string_view>

namespace oqbench {

void failpoint(std::string_view name);

}  // namespace oqbench
