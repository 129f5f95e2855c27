#pragma once
// The two queues of step 3, recursive_pairing (thesis names): TraversalQueue holds the QPH leaves
// (pair ids) still to process, QueryQueue the pairs whose query was issued but not yet read.
#include <cstdint>
#include <deque>

namespace oqbench::oq {

using TraversalQueue = std::deque<std::int32_t>;
using QueryQueue = std::deque<std::int32_t>;

}  // namespace oqbench::oq
