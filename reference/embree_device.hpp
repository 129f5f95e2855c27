#pragma once
// The one Embree device of the process. A device carries Embree's configuration, ISA selection
// and memory accounting; creating one per caster would repeat that set-up for nothing, and
// scenes built on one device can be traced from any thread. It is created on first use
// (thread-safe) and lives until the process exits (never released, so no caster or static
// destructor can outlive it).
#include <embree3/rtcore.h>

#include <string>

namespace oqbench {

RTCDevice embree_device();

// Throws std::runtime_error("Embree: <what>: <error>") when the device has a pending error
// (reported by Embree's error callback since the last check).
void check_embree(const char* what);

}  // namespace oqbench
