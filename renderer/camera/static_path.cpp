#include "renderer/camera/static_path.hpp"

#include "renderer/camera/pose_check.hpp"

namespace oqbench {

StaticPath::StaticPath(const CameraPose& pose, int frames) : pose_(pose), frames_(frames) {
  check_frame_count(frames);
  check_pose(pose, "the view");
}

CameraPose StaticPath::at(int frame) const {
  check_frame(frame);
  return pose_;
}

}  // namespace oqbench
