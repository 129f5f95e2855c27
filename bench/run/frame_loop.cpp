#include "bench/run/frame_loop.hpp"

#include "bench/failpoint.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/whitted/whitted_render.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace oqbench {

FrameLoop::FrameLoop(const BenchConfig& config, const RunOptions& options, const RunSetup& setup,
                     const WhittedTracer& tracer, RunMethods& methods, GroundTruth* truth, RunOutput& output)
    : options_(options),
      setup_(setup),
      tracer_(tracer),
      methods_(methods),
      truth_(truth),
      output_(output),
      images_(config.run.images),
      progress_(setup.frames(), options.progress && stderr_is_terminal()),
      image_files_(output.dir(), setup.scene.name),
      rows_(setup, tracer, truth, image_files_, progress_) {
  for (long long f : config.run.image_frames) image_frames_.push_back(f < 0 ? setup.frames() + f : f);
}

void FrameLoop::run(RunResult& result) {
  const int frames = setup_.frames();
  for (int frame = 0; frame < frames; ++frame) {
    if (options_.stop && options_.stop->load()) {
      result.interrupted = true;
      break;
    }
    if (frame < options_.resume_frames) {
      replay_frame(frame);
      progress_.update(frame + 1, "");
      continue;
    }
    run_frame(frame);
    result.frames_done = frame + 1;
    progress_.update(frame + 1, "");
    output_.frame_done(result.frames_done, frames, methods_);
  }
  progress_.finish();
}

bool FrameLoop::writes_images(int frame) const {
  return images_ && std::find(image_frames_.begin(), image_frames_.end(), frame) != image_frames_.end();
}

void FrameLoop::run_frame(int frame) {
  failpoint("frame", options_.stop);
  const PinholeCamera camera(setup_.path->at(frame), setup_.cast.width, setup_.cast.height);
  const bool write_images = writes_images(frame);
  // The shared rays of this frame: every (ray type, bounce) set the plan casts.
  RayTreeResults setup_res;
  const RayTree tree = trace_ray_tree(methods_.setup(), tracer_, camera, &setup_res);
  if (truth_) truth_->update(camera, tree);

  const FrameInput in{frame, camera, tree, setup_res, write_images};
  std::vector<FrameRow> rows;
  for (auto& m : methods_.methods())
    for (FrameRow& r : rows_.rows(m, in)) rows.push_back(std::move(r));
  if (write_images && truth_) {
    const TruthFrame& t = truth_->truth();
    image_files_.write(t.image, kGroundTruthImages, ImageKind::whitted, frame);
    for (const auto& [type, kind] : kSampledImages)
      if (setup_.plan.runs(type)) image_files_.write(t.sampled.of(type), kGroundTruthImages, kind, frame);
    if (setup_.frame_path) image_files_.write(t.direct, kGroundTruthImages, ImageKind::direct, frame);
    if (truth_->separate_reference()) {
      const TruthFrame& r = truth_->reference();
      image_files_.write(r.image, kReferenceImages, ImageKind::whitted, frame);
      if (setup_.frame_path) image_files_.write(r.direct, kReferenceImages, ImageKind::direct, frame);
    }
  }
  output_.write_rows(rows);
}

void FrameLoop::replay_frame(int frame) {
  const PinholeCamera camera(setup_.path->at(frame), setup_.cast.width, setup_.cast.height);
  RayTreeResults setup_res;
  const RayTree tree = trace_ray_tree(methods_.setup(), tracer_, camera, &setup_res);
  for (auto& m : methods_.methods()) {
    if (!m.caster->keeps_state()) continue;
    progress_.update(frame, fmt::format("frame {} {}: replaying", frame, m.name));
    RayTreeResults res;
    res.resize_for(tree);
    FrameStats ignored;
    for (std::size_t i = 0; i < tree.sets.size(); ++i)
      if (setup_.plan.at(tree.sets[i].type).run) trace_set(*m.caster, camera, tree, i, res, ignored);
    if (setup_.frame_path)
      if (FrameRenderer* fr = m.caster->frame_renderer())
        fr->render_frame(camera, setup_.light, ignored, tracer_.params());
  }
}

}  // namespace oqbench
