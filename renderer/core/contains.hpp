#pragma once
// Whether a range holds a value: the one "is x in this list" of the code (std::ranges::contains
// is C++23).
#include <algorithm>
#include <ranges>

namespace oqbench {

template <std::ranges::input_range R, typename T>
bool contains(const R& range, const T& value) {
  return std::ranges::find(range, value) != std::ranges::end(range);
}

}  // namespace oqbench
