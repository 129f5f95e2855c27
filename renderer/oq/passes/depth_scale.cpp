#include "renderer/oq/passes/depth_scale.hpp"

#include <algorithm>
#include <cmath>

namespace oqbench::oq {

float depth_scale_for(double max_distance) {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance)) return 1.f;
  int e = 0;
  std::frexp(2.0 * max_distance, &e);  // 2 * max_distance < 2^e
  e = std::clamp(e, -120, 120);
  return std::ldexp(1.f, -e);
}

}  // namespace oqbench::oq
