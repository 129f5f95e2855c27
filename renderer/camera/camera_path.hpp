#pragma once
// A scripted camera: the pose of every frame of a run, known in advance so that every method sees
// exactly the same views.
#include "renderer/core/pinhole_camera.hpp"

namespace oqbench {

class CameraPath {
 public:
  virtual ~CameraPath() = default;
  // Number of frames of the path (>= 1).
  virtual int frames() const = 0;
  // Pose of frame `frame` in [0, frames()); throws std::out_of_range otherwise.
  virtual CameraPose at(int frame) const = 0;

 protected:
  // Throws std::out_of_range for a frame outside [0, frames()).
  void check_frame(int frame) const;
};

}  // namespace oqbench
