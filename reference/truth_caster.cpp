#include "reference/truth_caster.hpp"

#include "reference/screen_tiles.hpp"
#include "reference/watertight.hpp"
#include "renderer/core/stopwatch.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace oqbench {

namespace {

// Runs body(tile, work) over all tiles in parallel and adds the work to `stats`.
template <typename F>
void for_each_tile(int width, int height, FrameStats& stats, const F& body) {
  const ScreenTiles tiles(width, height);
  std::atomic<std::uint64_t> box_tests{0}, tri_tests{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles.count()), [&](const tbb::blocked_range<int>& r) {
    TruthCaster::Work work;
    for (int i = r.begin(); i != r.end(); ++i) body(tiles[i], work);
    box_tests.fetch_add(work.box_tests, std::memory_order_relaxed);
    tri_tests.fetch_add(work.tri_tests, std::memory_order_relaxed);
  });
  stats.add("box_tests", box_tests.load());
  stats.add("tri_tests", tri_tests.load());
}

// A pixel's ray in double precision over (tmin, tmax).
struct PixelRay {
  glm::dvec3 org{0.0}, dir{0.0};
  double tmin = 0.0, tmax = 0.0;
};

// The ray of pixel (x, y) of an image of rays, if it is active.
bool image_ray(const RayImage& rays, int x, int y, PixelRay& out) {
  const Ray& r = rays.at(x, y);
  if (!r.active()) return false;
  out = PixelRay{glm::dvec3(r.org), glm::dvec3(r.dir), r.tnear, r.tfar};
  return true;
}

}  // namespace

TruthCaster::TruthCaster(const BvhBuildParams& params) : params_(params) {}

void TruthCaster::build(const Scene& scene) {
  const Stopwatch start;
  bvh_ = Bvh::build(scene, params_);
  const auto& order = bvh_.triangle_indices();
  triangles_.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t t = order[k];
    const glm::vec3 a = scene.corner(t, 0), b = scene.corner(t, 1), c = scene.corner(t, 2);
    triangles_[k] = {glm::dvec3(a), glm::dvec3(b), glm::dvec3(c), t, is_degenerate(a, b, c)};
  }
  build_ms_ = start.ms();
  built_ = true;
}

std::map<std::string, double> TruthCaster::build_info() const {
  auto info = bvh_.build_info();
  info["truth_build_ms"] = build_ms_;
  return info;
}

template <bool AnyHit>
bool TruthCaster::traverse(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Hit& hit, Work& work,
                           StackEntry* stack) const {
  if (bvh_.empty() || !(tmax >= tmin)) return false;
  const truth::PreparedRay ray(org, dir);
  if (!ray.valid) return false;
  const auto& nodes = bvh_.nodes();
  double best = tmax;
  bool found = false;
  double t_entry = 0.0;
  ++work.box_tests;
  if (!truth::intersect_box(ray, nodes[0].lo, nodes[0].hi, tmin, best, t_entry)) return false;

  int sp = 0;
  std::int32_t current = 0;
  while (true) {
    const BvhNode& node = nodes[std::size_t(current)];
    if (node.leaf()) {
      work.tri_tests += node.count();
      for (std::uint32_t k = node.first; k <= node.last; ++k) {
        const Triangle& tri = triangles_[k];
        truth::TriangleHit th;
        if (tri.degenerate || !truth::intersect_triangle(ray, tri.a, tri.b, tri.c, tmin, best, th)) continue;
        best = th.t;
        found = true;
        hit = Hit{float(th.t), tri.prim, float(th.u), float(th.v)};
        if constexpr (AnyHit) return true;
      }
    } else {
      double tl = 0.0, tr = 0.0;
      work.box_tests += 2;
      const BvhNode& l = nodes[std::size_t(node.left)];
      const BvhNode& r = nodes[std::size_t(node.right)];
      const bool hl = truth::intersect_box(ray, l.lo, l.hi, tmin, best, tl);
      const bool hr = truth::intersect_box(ray, r.lo, r.hi, tmin, best, tr);
      if (hl && hr) {
        const bool left_first = tl <= tr;
        stack[sp++] = {left_first ? node.right : node.left, left_first ? tr : tl};
        current = left_first ? node.left : node.right;
        continue;
      }
      if (hl || hr) {
        current = hl ? node.left : node.right;
        continue;
      }
    }
    // Next pending node, skipping those whose box starts beyond the closest hit so far (the same
    // comparison, with the same slack, as intersect_box would make).
    const double limit = best * (1.0 + truth::kSlabSlack);
    do {
      if (sp == 0) return found;
      --sp;
    } while (stack[sp].t_entry > limit);
    current = stack[sp].node;
  }
}

template <bool AnyHit>
bool TruthCaster::trace_one(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Hit& hit,
                            Work& work) const {
  std::vector<StackEntry> stack(stack_size());
  return traverse<AnyHit>(org, dir, tmin, tmax, hit, work, stack.data());
}

Hit TruthCaster::closest(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Work& work) const {
  Hit hit;
  trace_one<false>(org, dir, tmin, tmax, hit, work);
  return hit;
}

bool TruthCaster::occluded(const glm::dvec3& org, const glm::dvec3& dir, double tmin, double tmax, Work& work) const {
  Hit hit;
  return trace_one<true>(org, dir, tmin, tmax, hit, work);
}

template <bool AnyHit, typename RayOf, typename Store>
void TruthCaster::cast_pixels(int width, int height, FrameStats& stats, const RayOf& ray_of, const Store& store) const {
  if (!built_) throw std::logic_error("TruthCaster: trace before build");
  const Stopwatch start;
  for_each_tile(width, height, stats, [&](const ScreenTile& t, Work& work) {
    std::vector<StackEntry> stack(stack_size());
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) {
        PixelRay r;
        Hit hit;
        const bool found = ray_of(x, y, r) && traverse<AnyHit>(r.org, r.dir, r.tmin, r.tmax, hit, work, stack.data());
        store(std::size_t(y) * std::size_t(width) + std::size_t(x), found, hit);
      }
  });
  stats.cast_ms = start.ms();
}

void TruthCaster::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  require_image_span("TruthCaster", hits.size(), camera.width(), camera.height(), "hits");
  const glm::dvec3 eye(camera.origin());
  cast_pixels<false>(
      camera.width(), camera.height(), stats,
      [&](int x, int y, PixelRay& r) {
        r = PixelRay{eye, camera.direction_d(x, y), 0.0, std::numeric_limits<double>::infinity()};
        return true;
      },
      [&](std::size_t i, bool, const Hit& hit) { hits[i] = hit; });
}

void TruthCaster::trace_closest(RaySet /*set: no state per set*/, const RayImage& rays, std::span<Hit> hits,
                                FrameStats& stats) {
  require_image_span("TruthCaster", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("TruthCaster", hits.size(), rays.width, rays.height, "hits");
  cast_pixels<false>(
      rays.width, rays.height, stats, [&](int x, int y, PixelRay& r) { return image_ray(rays, x, y, r); },
      [&](std::size_t i, bool, const Hit& hit) { hits[i] = hit; });
}

void TruthCaster::trace_occluded(RaySet /*set: no state per set*/, const RayImage& rays,
                                 std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_image_span("TruthCaster", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("TruthCaster", occluded.size(), rays.width, rays.height, "occluded");
  cast_pixels<true>(
      rays.width, rays.height, stats, [&](int x, int y, PixelRay& r) { return image_ray(rays, x, y, r); },
      [&](std::size_t i, bool found, const Hit&) { occluded[i] = found ? 1 : 0; });
}

}  // namespace oqbench
