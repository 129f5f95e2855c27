#include "renderer/bvh/binned_sah_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace oqbench {

namespace {

struct PrimInfo {
  Bounds box;
  glm::vec3 centroid;
};

struct Bin {
  Bounds box;
  std::uint32_t count = 0;
};

// A node whose box is set and whose triangles (slots begin..end-1) still have to be split.
struct Task {
  std::int32_t node;
  std::uint32_t begin, end;
  Bounds centroids;
};

struct Split {
  int axis = -1;
  int bin = 0;  // the left side takes bins 0..bin-1
};

class BinnedSahBuilder {
 public:
  BinnedSahBuilder(const Scene& scene, const BvhBuildParams& params) : scene_(scene), params_(params) {}

  BvhTree run() {
    BvhTree tree;
    const std::size_t n = scene_.triangle_count();
    if (n == 0) return tree;
    if (n > std::size_t(UINT32_MAX) - 1) throw std::invalid_argument("Bvh: too many triangles");

    prims_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      PrimInfo& p = prims_[i];
      for (int k = 0; k < 3; ++k) p.box.grow(scene_.corner(i, k));
      p.centroid = p.box.center();
    }
    auto& idx = tree.triangle_indices;
    idx.resize(n);
    std::iota(idx.begin(), idx.end(), 0u);
    bins_.resize(3 * std::size_t(params_.bins));
    right_area_.resize(std::size_t(params_.bins));

    auto& nodes = tree.nodes;
    nodes.reserve(2 * (n / std::size_t(params_.max_leaf_triangles) + 1));
    nodes.emplace_back();
    const auto [root_box, root_centroids] = measure(idx, 0, std::uint32_t(n));
    set_range(nodes[0], root_box, 0, std::uint32_t(n));

    std::vector<Task> stack{{0, 0, std::uint32_t(n), root_centroids}};
    while (!stack.empty()) {
      const Task t = stack.back();
      stack.pop_back();
      if (t.end - t.begin <= std::uint32_t(params_.max_leaf_triangles)) continue;  // a leaf

      const Split split = find_split(idx, t);
      const std::uint32_t mid = split.axis >= 0 ? partition(idx, t, split) : median(idx, t);
      const auto [lbox, lcent] = measure(idx, t.begin, mid);
      const auto [rbox, rcent] = measure(idx, mid, t.end);

      const auto left = std::int32_t(nodes.size());
      nodes.emplace_back();
      nodes.emplace_back();
      BvhNode& parent = nodes[std::size_t(t.node)];
      parent.left = left;
      parent.right = left + 1;
      parent.axis = split.axis >= 0 ? split.axis : t.centroids.largest_axis();
      for (int side = 0; side < 2; ++side) {
        BvhNode& child = nodes[std::size_t(left + side)];
        child.parent = t.node;
        child.depth = parent.depth + 1;
        if (side == 0)
          set_range(child, lbox, t.begin, mid);
        else
          set_range(child, rbox, mid, t.end);
      }
      stack.push_back({left + 1, mid, t.end, rcent});  // the left child is processed first
      stack.push_back({left, t.begin, mid, lcent});
    }
    return tree;
  }

 private:
  static void set_range(BvhNode& node, const Bounds& box, std::uint32_t begin, std::uint32_t end) {
    node.lo = box.lo;
    node.hi = box.hi;
    node.first = begin;
    node.last = end - 1;
  }

  // Box of the triangles and box of their centroids, slots begin..end-1.
  std::pair<Bounds, Bounds> measure(const std::vector<std::uint32_t>& idx, std::uint32_t begin,
                                    std::uint32_t end) const {
    Bounds box, centroids;
    for (std::uint32_t k = begin; k < end; ++k) {
      const PrimInfo& p = prims_[idx[k]];
      box.grow(p.box);
      centroids.grow(p.centroid);
    }
    return {box, centroids};
  }

  // Bin of a centroid coordinate; written so that NaN or overflow cannot reach the int conversion.
  int bin_of(float c, float lo, float scale) const {
    const float f = (c - lo) * scale;
    const int last = params_.bins - 1;
    return f >= 1.f ? (f < float(last) ? int(f) : last) : 0;
  }

  Split find_split(const std::vector<std::uint32_t>& idx, const Task& t) {
    const int nb = params_.bins;
    float scale[3];
    bool usable[3];
    for (int a = 0; a < 3; ++a) {
      const float extent = t.centroids.hi[a] - t.centroids.lo[a];
      scale[a] = float(nb) / extent;
      usable[a] = extent > 0.f && std::isfinite(scale[a]);
    }
    if (!usable[0] && !usable[1] && !usable[2]) return {};

    std::fill(bins_.begin(), bins_.end(), Bin{});
    for (std::uint32_t k = t.begin; k < t.end; ++k) {
      const PrimInfo& p = prims_[idx[k]];
      for (int a = 0; a < 3; ++a) {
        if (!usable[a]) continue;
        Bin& b = bins_[std::size_t(a * nb + bin_of(p.centroid[a], t.centroids.lo[a], scale[a]))];
        b.box.grow(p.box);
        ++b.count;
      }
    }

    Split best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (!usable[a]) continue;
      const Bin* bins = &bins_[std::size_t(a * nb)];
      Bounds acc;
      for (int i = nb - 1; i > 0; --i) {  // right_area_[i]: area of bins i..nb-1
        acc.grow(bins[i].box);
        right_area_[std::size_t(i)] = double(acc.area());
      }
      acc = Bounds{};
      std::uint32_t left_count = 0;
      const std::uint32_t total = t.end - t.begin;
      for (int i = 1; i < nb; ++i) {  // plane between bins i-1 and i
        acc.grow(bins[i - 1].box);
        left_count += bins[i - 1].count;
        const std::uint32_t right_count = total - left_count;
        if (left_count == 0 || right_count == 0) continue;
        const double cost = double(acc.area()) * left_count + right_area_[std::size_t(i)] * right_count;
        if (cost < best_cost) {
          best_cost = cost;
          best = {a, i};
        }
      }
    }
    return best;
  }

  std::uint32_t partition(std::vector<std::uint32_t>& idx, const Task& t, const Split& s) const {
    const int a = s.axis;
    const float lo = t.centroids.lo[a];
    const float scale = float(params_.bins) / (t.centroids.hi[a] - t.centroids.lo[a]);
    const auto it = std::partition(idx.begin() + t.begin, idx.begin() + t.end, [&](std::uint32_t tri) {
      return bin_of(prims_[tri].centroid[a], lo, scale) < s.bin;
    });
    const auto mid = std::uint32_t(it - idx.begin());
    // Both sides are non-empty by construction of the candidates; keep the guarantee explicit.
    return (mid == t.begin || mid == t.end) ? median(idx, t) : mid;
  }

  // Object median along the widest centroid axis (any order when all centroids coincide).
  std::uint32_t median(std::vector<std::uint32_t>& idx, const Task& t) const {
    const std::uint32_t mid = t.begin + (t.end - t.begin) / 2;
    const int a = t.centroids.largest_axis();
    if (t.centroids.extent()[a] > 0.f) {
      std::nth_element(idx.begin() + t.begin, idx.begin() + mid, idx.begin() + t.end,
                       [&](std::uint32_t x, std::uint32_t y) { return prims_[x].centroid[a] < prims_[y].centroid[a]; });
    }
    return mid;
  }

  const Scene& scene_;
  BvhBuildParams params_;
  std::vector<PrimInfo> prims_;
  std::vector<Bin> bins_;           // 3 axes x bins, reused per node
  std::vector<double> right_area_;  // per bin, reused per node
};

}  // namespace

BvhTree build_binned_sah(const Scene& scene, const BvhBuildParams& params) {
  if (params.max_leaf_triangles < 1)
    throw std::invalid_argument("Bvh: max_leaf_triangles must be >= 1, got " +
                                std::to_string(params.max_leaf_triangles));
  if (params.bins < 2) throw std::invalid_argument("Bvh: bins must be >= 2, got " + std::to_string(params.bins));
  return BinnedSahBuilder(scene, params).run();
}

}  // namespace oqbench
