#include "renderer/oq/pairing/pairing.hpp"

#include "renderer/core/ray.hpp"
#include "renderer/core/stopwatch.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace oqbench::oq {

namespace {
// A pair split again within this many frames of its merge churns (merge hysteresis).
constexpr int kChurnFrames = 4;
// The longest a leaf that keeps coming back after a demotion stays undemoted.
constexpr int kMaxDemoteHold = 32;
}  // namespace

Pairing::Pairing(std::span<const BvhNode> nodes, const ScreenPatchHierarchy& sph, const PairingOptions& options)
    : nodes_(nodes), sph_(&sph), options_(options), rng_(options.seed) {
  if (options.query_batch < 1) throw std::invalid_argument("pairing: query_batch < 1");
  if (!(options.requery_probability >= 0.0 && options.requery_probability <= 1.0))
    throw std::invalid_argument("pairing: requery_probability outside [0, 1]");
  if (options.invisible_requery_interval < 1) throw std::invalid_argument("pairing: invisible_requery_interval < 1");
  if (options.max_merge_hold < 0) throw std::invalid_argument("pairing: max_merge_hold < 0");
  if (options.query_wave < 0) throw std::invalid_argument("pairing: query_wave < 0");
  if (!nodes_.empty()) root_area_ = nodes_[0].bounds().area();
}

void Pairing::reset() { qph_.reset(0, 0); }

void Pairing::set_live_patches(std::vector<std::uint8_t> live) {
  if (!live.empty() && live.size() != sph_->size())
    throw std::invalid_argument("pairing: live patch mask of " + std::to_string(live.size()) +
                                " entries for an SPH of " + std::to_string(sph_->size()));
  live_ = std::move(live);
}

void Pairing::begin_frame(bool temporal_coherence) {
  ++frame_;
  counters_ = PairingCounters{};
  if (!temporal_coherence) reset();
  traversal_queue_.clear();
  query_queue_.clear();
  newly_visible_.clear();
}

bool Pairing::culled(const QueryPair& q) const {
  return bounds_ && !bounds_->may_hit(std::size_t(q.patch), nodes_[std::size_t(q.node)].bounds());
}

void Pairing::mark_culled(QueryPair& q) {
  q.visible = false;
  q.queried_frame = frame_;  // decided this frame, as a query would have
  ++counters_.pairs_culled;
}

bool Pairing::terminal(const QueryPair& q) const {
  return nodes_[std::size_t(q.node)].leaf() && sph_->is_leaf(std::size_t(q.patch));
}

// Step 1. Children before parents, so a chain of all-invisible subtrees collapses in one pass.
void Pairing::merge_previously_invisible_pairs() {
  if (nodes_.empty()) return;
  std::vector<std::int32_t> preorder, stack{QueryPairHierarchy::root()};
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    const QueryPair& q = qph_.pair(i);
    if (q.leaf()) continue;
    preorder.push_back(i);
    for (int k = 0; k < q.child_count; ++k) stack.push_back(q.children[std::size_t(k)]);
  }
  for (auto it = preorder.rbegin(); it != preorder.rend(); ++it) {
    const QueryPair& q = qph_.pair(*it);
    bool all_invisible = true;
    for (int k = 0; k < q.child_count && all_invisible; ++k) {
      const QueryPair& c = qph_.pair(q.children[std::size_t(k)]);
      // A leaf demoted after the last frame (no hit of its own) has not been queried since: it is
      // left for step 3 to query, where coming back visible starts its demotion hold. Merging it
      // now would re-create it without that history, and the merge, the split and the demotion
      // would repeat every other frame.
      all_invisible = c.leaf() && !c.visible && c.demoted_frame != frame_ - 1;
    }
    if (!all_invisible) continue;
    QueryPair& m = qph_.pair(*it);
    if (m.merge_hold.active(frame_)) {  // merged and split again recently: keep the children
      ++counters_.merges_held;
      continue;
    }
    qph_.remove_children(*it);
    m.visible = false;
    m.merged_frame = frame_;
    ++counters_.merges;
  }
}

// Step 2.
void Pairing::render_previously_visible_pairs(PairingBackend& backend) {
  if (nodes_.empty()) return;
  render_list_.clear();
  for (const std::int32_t i : qph_.leaves()) {
    QueryPair& q = qph_.pair(i);
    if (!patch_live(q.patch)) {  // nothing to cast there this frame
      q.visible = false;
      ++counters_.pairs_skipped;
      continue;
    }
    if (!q.visible && defer_invisible(q)) {  // stays an invisible leaf until its frame comes
      ++counters_.queries_deferred;
      continue;
    }
    if (culled(q)) {  // no ray of the patch can reach the box: invisible, nothing to render or query
      mark_culled(q);
      continue;
    }
    traversal_queue_.push_back(i);
    if (!q.visible) continue;
    q.rendered_frame = frame_;
    render_list_.push_back(PairRef{q.node, q.patch});
  }
  if (!render_list_.empty()) backend.render_pairs(render_list_);
  counters_.pairs_rendered += render_list_.size();
}

bool Pairing::defer_invisible(const QueryPair& q) const {
  const int k = options_.invisible_requery_interval;
  if (k <= 1 || q.queried_frame < 0) return false;  // exact, or never queried: query now
  // A fixed hash of (node, patch) spreads the leaves over the k phases.
  const std::uint64_t h = (std::uint64_t(std::uint32_t(q.node)) * 0x9E3779B97F4A7C15ull) ^
                          (std::uint64_t(std::uint32_t(q.patch)) * 0xC2B2AE3D27D4EB4Full);
  return (std::uint64_t(frame_) + (h >> 32)) % std::uint64_t(k) != 0;
}

bool Pairing::requery_now() {
  const double p = options_.requery_probability;
  if (p <= 0.0) return false;
  if (p >= 1.0) return true;
  // 53 random bits -> [0, 1): the same sequence on every platform (mt19937_64 is fully specified).
  return double(rng_() >> 11) * 0x1.0p-53 < p;
}

std::int32_t Pairing::acquire_slot() {
  if (!free_slots_.empty()) {
    const std::int32_t s = free_slots_.back();
    free_slots_.pop_back();
    return s;
  }
  return slot_count_++;
}

// Step 3.
void Pairing::recursive_pairing(PairingBackend& backend) {
  if (nodes_.empty()) return;
  if (options_.query_wave <= 0) {
    query_pairs(backend, traversal_queue_);
    return;
  }
  while (!traversal_queue_.empty()) {
    take_wave(backend);
    query_pairs(backend, wave_);
    render_newly_visible_pairs(backend);
  }
}

void Pairing::take_wave(const PairingBackend& backend) {
  const std::size_t n = std::min(traversal_queue_.size(), std::size_t(options_.query_wave));
  std::vector<std::pair<float, std::size_t>> order(traversal_queue_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = {near_of(backend, traversal_queue_[i]), i};
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(n), order.end());
  std::vector<std::uint8_t> taken(order.size(), 0);
  wave_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    wave_.push_back(traversal_queue_[order[k].second]);
    taken[order[k].second] = 1;
  }
  TraversalQueue rest;
  for (std::size_t i = 0; i < taken.size(); ++i)
    if (!taken[i]) rest.push_back(traversal_queue_[i]);
  traversal_queue_.swap(rest);
}

float Pairing::near_of(const PairingBackend& backend, std::int32_t id) {
  const QueryPair& q = qph_.pair(id);
  if (near_cache_.size() <= std::size_t(id)) near_cache_.resize(std::size_t(id) + 1);
  NearCache& c = near_cache_[std::size_t(id)];
  // Keyed by the pair too: an id freed by a merge may come back as another pair.
  if (c.frame != frame_ || c.node != q.node || c.patch != q.patch)
    c = NearCache{frame_, q.node, q.patch, backend.near_distance(PairRef{q.node, q.patch})};
  return c.near;
}

void Pairing::query_pairs(PairingBackend& backend, TraversalQueue& queue) {
  const std::size_t batch = std::size_t(options_.query_batch);
  // Queries in flight are bounded so that the pool of GL query objects stays small.
  const std::size_t max_in_flight = 4 * batch;
  while (!queue.empty() || !query_queue_.empty()) {
    std::size_t issued = 0;
    while (!queue.empty() && issued < batch && query_queue_.size() < max_in_flight) {
      const std::int32_t id = queue.front();
      queue.pop_front();
      QueryPair& q = qph_.pair(id);
      if (!patch_live(q.patch)) {  // a child of a split whose quarter holds no live ray
        q.visible = false;
        ++counters_.pairs_skipped;
        continue;
      }
      if (q.visible) {
        if (!requery_now()) continue;  // rendered in step 2; stays a visible leaf
        ++counters_.requeries;
      }
      if (options_.visibility_threshold == 0 && backend.certainly_visible(PairRef{q.node, q.patch})) {
        q.queried_frame = frame_;
        ++counters_.queries_certain;
        handle_result(id, true, false);  // children (if it splits) go into TraversalQueue
        continue;
      }
      q.query = acquire_slot();
      q.queried_frame = frame_;
      backend.issue_query(q.query, PairRef{q.node, q.patch});
      query_queue_.push_back(id);
      ++issued;
    }
    counters_.queries += issued;
    if (issued > 0) backend.flush_queries();
    // Read what is ready; wait only when there is nothing left to issue (or too much in flight).
    while (!query_queue_.empty()) {
      const std::int32_t id = query_queue_.front();
      const std::int32_t slot = qph_.pair(id).query;
      const bool ready = backend.query_ready(slot);
      if (!ready && !queue.empty() && query_queue_.size() < max_in_flight) break;
      std::uint64_t samples;
      if (ready) {
        samples = backend.query_samples(slot);
      } else {
        const Stopwatch t0;
        samples = backend.query_samples(slot);
        counters_.query_wait_ms += t0.ms();
      }
      query_queue_.pop_front();
      qph_.pair(id).query = -1;
      free_slots_.push_back(slot);
      handle_result(id, samples > options_.visibility_threshold);
    }
  }
}

void Pairing::handle_result(std::int32_t id, bool visible, bool queried) {
  QueryPair& q = qph_.pair(id);
  const bool was_visible = q.visible;
  q.visible = visible;
  if (!visible) return;  // an invisible pair stays a leaf
  if (queried) ++counters_.queries_visible;
  const SplitChoice choice =
      choose_split(options_.split, nodes_[std::size_t(q.node)], root_area_, *sph_, std::size_t(q.patch));
  if (choice == SplitChoice::None) {
    if (!was_visible) newly_visible_.push_back(id);
    if (!was_visible && q.demoted_frame >= 0 && frame_ - q.demoted_frame <= 1) {
      // Demoted after the last frame and visible again at once: its box stays in front of hits
      // its triangles never win. Keep it visible for the next 1, 2, 4, ... frames (hysteresis).
      q.demote_hold.extend(frame_, kMaxDemoteHold);
    }
    return;
  }
  split(id, choice);
}

void Pairing::split(std::int32_t id, SplitChoice choice) {
  ++counters_.splits;
  QueryPair& q = qph_.pair(id);
  if (options_.max_merge_hold > 0 && q.merged_frame >= 0 && frame_ - q.merged_frame <= kChurnFrames)  // churn
    q.merge_hold.extend(frame_, options_.max_merge_hold);
  const std::int32_t node = q.node, patch = q.patch;  // q does not outlive add_child (the pool grows)
  if (choice == SplitChoice::Bvh) {
    const BvhNode& n = nodes_[std::size_t(node)];
    queue_child(qph_.add_child(id, n.left, patch));
    queue_child(qph_.add_child(id, n.right, patch));
    return;
  }
  const ScreenPatchHierarchy::Children ch = sph_->children(std::size_t(patch));
  for (int k = 0; k < ch.count; ++k) queue_child(qph_.add_child(id, node, std::int32_t(ch.index[std::size_t(k)])));
}

// A new (invisible) child of a split: into TraversalQueue, unless no ray of its patch can reach
// its box (it stays an invisible leaf without a query). A patch without a live ray is left to
// step 3, which counts it in pairs_skipped.
void Pairing::queue_child(std::int32_t id) {
  QueryPair& c = qph_.pair(id);
  if (patch_live(c.patch) && culled(c)) {
    mark_culled(c);
    return;
  }
  traversal_queue_.push_back(id);
}

// Step 4.
void Pairing::render_newly_visible_pairs(PairingBackend& backend) {
  if (nodes_.empty()) return;
  render_list_.clear();
  for (const std::int32_t i : newly_visible_) {
    QueryPair& q = qph_.pair(i);
    q.rendered_frame = frame_;
    render_list_.push_back(PairRef{q.node, q.patch});
  }
  if (!render_list_.empty()) backend.render_pairs(render_list_);
  counters_.pairs_rendered += render_list_.size();
  counters_.pairs_rendered_new += render_list_.size();
  newly_visible_.clear();
}

void Pairing::demote_leaves_without_hits(std::span<const std::uint32_t> ids,
                                         std::span<const std::int32_t> leaf_of_triangle) {
  if (nodes_.empty() || ids.size() != std::size_t(sph_->width()) * std::size_t(sph_->height())) return;
  // Per SPH leaf, the BVH leaves holding a hit of one of its pixels (sorted, unique).
  std::vector<std::vector<std::int32_t>> hit_nodes(sph_->size());
  for (const std::uint32_t leaf : sph_->leaves()) {
    const ScreenPatch& p = sph_->patch(leaf);
    std::vector<std::int32_t>& v = hit_nodes[leaf];
    for (int y = p.y0; y < p.y1; ++y)
      for (int x = p.x0; x < p.x1; ++x) {
        const std::uint32_t id = ids[std::size_t(y) * std::size_t(sph_->width()) + std::size_t(x)];
        if (id != kNoHit && id < leaf_of_triangle.size()) v.push_back(leaf_of_triangle[id]);
      }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  for (const std::int32_t i : qph_.leaves()) {
    QueryPair& q = qph_.pair(i);
    if (!q.visible || !sph_->is_leaf(std::size_t(q.patch))) continue;
    const std::vector<std::int32_t>& v = hit_nodes[std::size_t(q.patch)];
    if (std::binary_search(v.begin(), v.end(), q.node) || q.demote_hold.active(frame_)) continue;
    q.visible = false;
    q.demoted_frame = frame_;
    ++counters_.leaves_demoted;
  }
}

void Pairing::run_frame(PairingBackend& backend, bool temporal_coherence) {
  begin_frame(temporal_coherence);
  merge_previously_invisible_pairs();
  render_previously_visible_pairs(backend);
  recursive_pairing(backend);
  render_newly_visible_pairs(backend);
}

}  // namespace oqbench::oq
