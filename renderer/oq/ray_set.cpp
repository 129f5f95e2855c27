#include "renderer/oq/ray_set.hpp"

namespace oqbench::oq {

std::string ray_set_name(const RaySetKey& key) {
  return (key.init == RayInit::FrameGpu ? "frame:" : "") + std::string(ray_type_name(key.type));
}

}  // namespace oqbench::oq
