#include "renderer/camera/view_sequence_path.hpp"

#include "renderer/camera/pose_check.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

namespace oqbench {

ViewSequencePath::ViewSequencePath(std::vector<CameraPose> views, int frames)
    : views_(std::move(views)), frames_(frames) {
  check_frame_count(frames);
  if (views_.empty()) throw InputError("a view sequence needs at least one view");
  if (std::size_t(frames) < views_.size())
    throw InputError(
        fmt::format("{} frames cannot show {} views (frames must be >= the number of views)", frames, views_.size()));
  for (std::size_t i = 0; i < views_.size(); ++i) check_pose(views_[i], fmt::format("view {}", i));
}

int ViewSequencePath::view_of(int frame) const {
  check_frame(frame);
  // 64-bit product: frames * views may exceed int for long runs.
  return int((long long)frame * (long long)views_.size() / (long long)frames_);
}

CameraPose ViewSequencePath::at(int frame) const { return views_[std::size_t(view_of(frame))]; }

}  // namespace oqbench
