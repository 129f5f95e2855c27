#include "renderer/oq/ray_set.hpp"

#include <fmt/format.h>

namespace oqbench::oq {

std::string ray_set_name(const RaySetKey& key) {
  const std::string_view frame = key.init == RayInit::FrameGpu ? "frame:" : "";
  if (is_sampled(key.type)) return fmt::format("{}{}:{}", frame, ray_type_name(key.type), key.sample);
  return fmt::format("{}{}", frame, ray_type_name(key.type));
}

}  // namespace oqbench::oq
