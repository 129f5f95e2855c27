#include "renderer/oq/ray_set_pairings.hpp"

#include "renderer/core/stopwatch.hpp"
#include "renderer/oq/pairing/live_patch_mask.hpp"

#include <span>
#include <utility>

namespace oqbench::oq {

RaySetPairings::RaySetPairings(const OqParams& params, const Bvh& bvh, const OqGpuScene& gpu, PairPrograms& programs,
                               PassClock& clock)
    : params_(params), bvh_(bvh), gpu_(gpu), programs_(programs), clock_(clock) {}

CastSet& RaySetPairings::ensure(const RaySetKey& key, int width, int height) {
  CastSet& s = sets_[key];
  last_ = &s;
  if (s.sph && s.sph->width() == width && s.sph->height() == height) return s;
  // New, or its resolution changed (e.g. a bounce with more layers): a QPH over another SPH.
  s.key = key;
  s.frames = 0;
  s.passes.reset();
  s.pairing.reset();
  const GpuPoolScope pool(GpuPool::pairing);
  s.sph = std::make_unique<ScreenPatchHierarchy>(width, height, params_.sph_depth, params_.min_patch_pixels);
  s.passes =
      std::make_unique<GlPairPasses>(gpu_, bvh_, *s.sph, programs_.get(key.source, key.any_hit, params_.gpu_counters),
                                     key.source, key.any_hit, params_.gpu_counters);
  s.passes->set_early_out_rounds(params_.early_out_rounds);
  s.passes->set_clip_footprint(params_.clip_footprint);
  s.passes->set_batched_queries(params_.batched_queries);
  s.passes->set_certain_visibility(params_.certain_visibility, params_.query_stride);
  s.pairing = std::make_unique<Pairing>(std::span<const BvhNode>(bvh_.nodes()), *s.sph, params_.pairing);
  return s;
}

void RaySetPairings::set_live_patches(CastSet& s, std::vector<std::uint8_t> live) {
  s.live_patches = live_patch_count(*s.sph, live);
  s.pairing->set_live_patches(std::move(live));
}

void RaySetPairings::set_patch_bounds(CastSet& s, PatchRayBounds bounds) {
  s.bounds = std::move(bounds);
  s.pairing->set_patch_bounds(&s.bounds);
}

void RaySetPairings::cast(CastSet& s) {
  Pairing& p = *s.pairing;
  ++s.frames;
  s.passes->reset_counters();
  {
    // CPU work only: timed on the CPU (a GPU timer would see nothing of it).
    const Stopwatch t0;
    p.begin_frame(params_.temporal_coherence);
    p.merge_previously_invisible_pairs();
    merge_ms_ += t0.ms();
  }
  {
    auto sc = clock_.scope("render_visible");
    p.render_previously_visible_pairs(*s.passes);
  }
  {
    auto sc = clock_.scope("query");
    p.recursive_pairing(*s.passes);
  }
  {
    auto sc = clock_.scope("render_new");
    p.render_newly_visible_pairs(*s.passes);
  }
}

void RaySetPairings::demote_stale_leaves(CastSet& s) {
  // Primary rays only. An any-hit target keeps one occluder per ray, so a leaf that occludes rays
  // another leaf occluded first has no id of its own there; and the incoherent reflection and
  // refraction rays keep re-finding what was demoted. Measured (default room, 256x192, frames
  // 2-7): primary box tests -24%, triangle tests -12%; reflection queries +40%, refraction queries
  // x4, shadow queries +60% with it.
  if (!params_.demote_stale_leaves || s.key.any_hit || s.key.type != RayType::primary) return;
  const Stopwatch t0;
  if (leaf_of_triangle_.empty()) leaf_of_triangle_ = bvh_.leaf_of_triangle();  // once, on first use
  s.pairing->demote_leaves_without_hits(s.passes->hit_ids(), leaf_of_triangle_);
  merge_ms_ += t0.ms();
}

void RaySetPairings::report_times(FrameStats& stats, CastRow row) {
  clock_.report(stats);
  stats.pass_ms["merge"] += merge_ms_;
  merge_ms_ = 0.0;
  stats.cast_ms = cast_ms(stats.pass_ms, row);
}

void RaySetPairings::add_counters(CastSet& s, FrameStats& stats, bool test_counters) {
  // The pairing's counters that are FrameStats counters of the same names.
  static constexpr std::pair<const char*, std::uint64_t PairingCounters::*> kCounters[] = {
      {"queries", &PairingCounters::queries},
      {"queries_visible", &PairingCounters::queries_visible},
      {"queries_certain", &PairingCounters::queries_certain},
      {"pairs_rendered", &PairingCounters::pairs_rendered},
      {"pairs_skipped", &PairingCounters::pairs_skipped},
      {"pairs_culled", &PairingCounters::pairs_culled},
      {"splits", &PairingCounters::splits},
      {"merges", &PairingCounters::merges},
      {"merges_held", &PairingCounters::merges_held},
      {"leaves_demoted", &PairingCounters::leaves_demoted},
      {"requeries", &PairingCounters::requeries}};
  const PairingCounters& k = s.pairing->counters();
  stats.pass_ms["query_wait"] += k.query_wait_ms;
  for (const auto& [name, counter] : kCounters) stats.add(name, k.*counter);
  stats.add("qph_pairs", s.pairing->qph().pair_count());
  stats.add("qph_leaves", s.pairing->qph().leaf_count());
  stats.add("query_draws", s.passes->query_draws());
  if (!test_counters) return;
  s.passes->read_counters();
  stats.add("box_tests", s.passes->box_tests());
  stats.add("tri_tests", s.passes->tri_tests());
}

const CastSet* RaySetPairings::find(const RaySetKey& key) const {
  const auto it = sets_.find(key);
  return it == sets_.end() ? nullptr : &it->second;
}

std::vector<RaySetInfo> RaySetPairings::infos() const {
  std::vector<RaySetInfo> out;
  for (const auto& [key, s] : sets_) {
    RaySetInfo i;
    i.key = key;
    i.width = s.sph->width();
    i.height = s.sph->height();
    i.frames = s.frames;
    i.last = s.pairing->counters();
    i.qph_pairs = s.pairing->qph().pair_count();
    i.qph_leaves = s.pairing->qph().leaf_count();
    i.live_patches = s.live_patches;
    i.ray_origin_texture = s.passes->ray_origin_texture();
    i.query_box_tests = s.passes->query_box_tests();
    out.push_back(i);
  }
  return out;
}

void RaySetPairings::reset_pairing() {
  for (auto& [key, set] : sets_)
    if (set.pairing) set.pairing->reset();
}

}  // namespace oqbench::oq
