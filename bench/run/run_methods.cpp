#include "bench/run/run_methods.hpp"

#include "bench/method_registry.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/frame_renderer.hpp"
#include "renderer/core/stopwatch.hpp"

namespace oqbench {

RunMethods::RunMethods(const BenchConfig& config, const Scene& scene, const RayPlan& plan, RunMetadata& meta)
    : config_(config), scene_(scene) {
  for (const auto& name : config.run.methods) {
    MethodState m{name, make_method(name, config), 0.0};
    const Stopwatch t0;
    m.caster->build(scene);
    m.build_ms = t0.ms();
    if (FrameRenderer* fr = m.caster->frame_renderer()) fr->plan_gbuffer(plan.gbuffer_channels);
    meta.add_method(name, m.build_ms, m.caster->build_info(), m.caster->description());
    methods_.push_back(std::move(m));
  }
  if (config.run.validate) truth_ = method_or_own("truth", own_truth_);
  setup_ = method_or_own(config.run.setup_tracer, own_setup_);
}

RayCaster* RunMethods::method_or_own(const std::string& name, std::unique_ptr<RayCaster>& own) {
  for (auto& m : methods_)
    if (m.name == name) return m.caster.get();
  if (name == "truth" && truth_) return truth_;  // the validating truth, built already
  own = make_reference_caster(name, config_.reference);
  own->build(scene_);
  return own.get();
}

}  // namespace oqbench
