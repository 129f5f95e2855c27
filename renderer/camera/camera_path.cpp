#include "renderer/camera/camera_path.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace oqbench {

void CameraPath::check_frame(int frame) const {
  if (frame < 0 || frame >= frames())
    throw std::out_of_range(fmt::format("camera path: frame {} is outside [0, {})", frame, frames()));
}

}  // namespace oqbench
