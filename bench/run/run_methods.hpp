#pragma once
// A run's methods, each built once (timed) on the scene, and the two casters every frame needs
// besides them: the validating truth (run.validate) and the setup tracer (run.setup_tracer), whose
// untimed hits every frame's secondary rays are derived from, so that every method casts the same
// rays. Each of the two is the run's own method of that name when it has one (their casts are
// stateless), so that no second BVH evicts the measured one from the caches between frames;
// else one of its own.
#include "bench/config.hpp"
#include "bench/run_metadata.hpp"
#include "renderer/core/ray_caster.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/plan/ray_plan.hpp"

#include <memory>
#include <string>
#include <vector>

namespace oqbench {

struct MethodState {
  std::string name;
  std::unique_ptr<RayCaster> caster;
  double build_ms = 0.0;
};

class RunMethods {
 public:
  // Builds run.methods in order (a frame renderer is given the plan's G-buffer channels), each
  // entered in `meta` once built, then the truth and the setup tracer. `scene` must outlive this.
  RunMethods(const BenchConfig& config, const Scene& scene, const RayPlan& plan, RunMetadata& meta);

  std::vector<MethodState>& methods() { return methods_; }
  const std::vector<MethodState>& methods() const { return methods_; }
  RayCaster* truth() const { return truth_; }  // null without validation
  RayCaster& setup() const { return *setup_; }

 private:
  // The run's method of that name or, for "truth", the validating truth; else one of its own,
  // built, kept in `own`.
  RayCaster* method_or_own(const std::string& name, std::unique_ptr<RayCaster>& own);

  const BenchConfig& config_;
  const Scene& scene_;
  std::vector<MethodState> methods_;
  RayCaster* truth_ = nullptr;
  std::unique_ptr<RayCaster> own_truth_;
  RayCaster* setup_ = nullptr;
  std::unique_ptr<RayCaster> own_setup_;
};

}  // namespace oqbench
