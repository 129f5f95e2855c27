#pragma once
// A list of fixed views shown one after the other, each held for an equal share of the frames:
// frame f shows view floor(f * views / frames). The Aila-Laine protocol (five views, each measured
// over several launches) is such a sequence.
#include "renderer/camera/camera_path.hpp"

#include <vector>

namespace oqbench {

class ViewSequencePath final : public CameraPath {
 public:
  // Throws InputError for no views, frames < views (a view would be skipped) or a bad pose.
  ViewSequencePath(std::vector<CameraPose> views, int frames);

  int frames() const override { return frames_; }
  CameraPose at(int frame) const override;
  // Which view frame `frame` shows.
  int view_of(int frame) const;
  const std::vector<CameraPose>& views() const { return views_; }

 private:
  std::vector<CameraPose> views_;
  int frames_;
};

}  // namespace oqbench
