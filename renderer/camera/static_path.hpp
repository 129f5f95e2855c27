#pragma once
// One view repeated for N frames: the thesis's measurement protocol (50 frames of one view).
#include "renderer/camera/camera_path.hpp"

namespace oqbench {

class StaticPath final : public CameraPath {
 public:
  // Throws InputError for frames < 1.
  StaticPath(const CameraPose& pose, int frames);

  int frames() const override { return frames_; }
  CameraPose at(int frame) const override;

 private:
  CameraPose pose_;
  int frames_;
};

}  // namespace oqbench
