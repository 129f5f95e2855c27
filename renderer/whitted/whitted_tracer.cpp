#include "renderer/whitted/whitted_tracer.hpp"

#include "renderer/core/secondary_rays.hpp"
#include "renderer/shading/phong.hpp"
#include "renderer/shading/scatter.hpp"
#include "renderer/whitted/sampled_sets.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace oqbench {

namespace {

bool any_positive(const glm::vec3& v) { return v.x > 0.f || v.y > 0.f || v.z > 0.f; }

float max_component(const glm::vec3& v) { return std::max({v.x, v.y, v.z}); }

// The closest-hit sets whose hits are at `level`, in order.
std::vector<std::size_t> closest_sets(const RayTree& tree, int level) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < tree.sets.size(); ++i)
    if (!tree.sets[i].occlusion() && !tree.sets[i].sampled() && tree.sets[i].hit_level() == level) out.push_back(i);
  return out;
}

const std::vector<Hit>& hits_of(const RayTreeResults& r, const RayTree& tree, std::size_t set) {
  if (set >= r.hits.size() || r.hits[set].size() != tree.sets[set].rays.rays.size())
    throw std::invalid_argument("WhittedTracer: the results lack the hits of a ray set");
  return r.hits[set];
}

// Calls f(node, set, i, hit) for every active ray i of the `sources` sets that hits, in parallel;
// node is the ray's index in node order (the sources' rays one after the other).
template <class F>
void for_each_hit(const RayTree& tree, const std::vector<std::size_t>& sources, const RayTreeResults& feed,
                  const F& f) {
  std::size_t base = 0;
  for (std::size_t s : sources) {
    const RayTreeSet& src = tree.sets[s];
    const std::vector<Hit>& hits = hits_of(feed, tree, s);
    const std::size_t n = src.rays.rays.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        if (src.rays.rays[i].active() && hits[i].hit()) f(base + i, src, i, hits[i]);
    });
    base += n;
  }
}

RayTreeSet make_set(RayType type, int bounce, int width, int height, int layers) {
  RayTreeSet s;
  s.type = type;
  s.bounce = bounce;
  s.layers = layers;
  s.rays = RayImage(width, height * layers);
  if (type != RayType::shadow) s.weight.assign(s.rays.rays.size(), glm::vec3(0.f));
  return s;
}

}  // namespace

WhittedTracer::WhittedTracer(const Scene& scene, std::vector<OpticalProperties> optics, const glm::vec3& light,
                             const WhittedParams& params)
    : scene_(&scene), optics_(std::move(optics)), light_(light), params_(params), diagonal_(scene.bounds().diagonal()) {
  if (optics_.size() != scene.materials.size())
    throw std::invalid_argument("WhittedTracer: one OpticalProperties per material expected");
  if (params_.max_depth < 0) throw std::invalid_argument("WhittedTracer: max_depth < 0");
}

RayTree WhittedTracer::begin(const PinholeCamera& camera) const {
  RayImage rays(camera.width(), camera.height());
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      Ray& r = rays.rays[std::size_t(y) * std::size_t(camera.width()) + std::size_t(x)];
      r.org = camera.origin();
      r.dir = camera.direction(x, y);
      r.tnear = 0.f;
      r.tfar = kInfinity;
    }
  RayTree tree = begin(rays);
  tree.sets[0].camera = true;
  return tree;
}

RayTree WhittedTracer::begin(const RayImage& rays) const {
  RayTree tree;
  tree.width = rays.width;
  tree.height = rays.height;
  RayTreeSet s;
  s.type = RayType::primary;
  s.bounce = 0;
  s.layers = 1;
  s.rays = rays;
  s.weight.resize(rays.rays.size());
  for (std::size_t i = 0; i < rays.rays.size(); ++i) s.weight[i] = glm::vec3(rays.rays[i].active() ? 1.f : 0.f);
  s.active = s.rays.active_count();
  tree.sets.push_back(std::move(s));
  return tree;
}

int WhittedTracer::add_shadow_set(RayTree& tree, int level, const RayTreeResults& feed) const {
  if (!params_.shadows) return -1;
  const std::vector<std::size_t> sources = closest_sets(tree, level);
  if (sources.empty()) return -1;
  int layers = 0;
  for (std::size_t s : sources) layers += tree.sets[s].layers;
  RayTreeSet out = make_set(RayType::shadow, level, tree.width, tree.height, layers);
  const int index = int(tree.sets.size());
  std::size_t offset = 0;
  for (std::size_t s : sources) {
    tree.sets[s].shadow_set = index;
    tree.sets[s].shadow_offset = offset;
    offset += tree.sets[s].rays.rays.size();
  }
  // Shadow ray j of the set is node j: the sources' rays in order.
  for_each_hit(tree, sources, feed, [&](std::size_t node, const RayTreeSet& src, std::size_t i, const Hit& h) {
    const std::uint32_t mid = scene_->material_ids[h.prim];
    if (!takes_direct_light(scene_->materials[mid], optics_[mid])) return;
    // make_shadow_rays' rule, with the ray's origin as the eye.
    out.rays.rays[node] = shadow_ray(*scene_, h, src.rays.rays[i].org, light_, diagonal_, params_.ray_offset_scale);
  });
  out.active = out.rays.active_count();
  tree.sets.push_back(std::move(out));
  return index;
}

// The children of one type (k = 0 reflection, 1 refraction) of every node, i.e. of every ray whose
// hit is at the level: in node order (the sources, then their rays).
struct WhittedTracer::Children {
  std::vector<Ray> ray[2];
  std::vector<glm::vec3> weight[2];
};

WhittedTracer::Children WhittedTracer::scatter_children(const RayTree& tree, const std::vector<std::size_t>& sources,
                                                        const RayTreeResults& feed) const {
  const bool want[2] = {params_.reflection, params_.refraction};
  std::size_t nodes = 0;
  for (std::size_t s : sources) nodes += tree.sets[s].rays.rays.size();
  Children kids;
  for (int k = 0; k < 2; ++k) {
    kids.ray[k].assign(nodes, Ray::inactive());
    kids.weight[k].assign(nodes, glm::vec3(0.f));
  }
  for_each_hit(tree, sources, feed, [&](std::size_t node, const RayTreeSet& src, std::size_t i, const Hit& h) {
    const Ray& ray = src.rays.rays[i];
    const OpticalProperties& o = optics_[scene_->material_ids[h.prim]];
    if (!o.reflective && !o.refractive) return;
    const SurfacePoint sp = surface_point(*scene_, h, ray.org);
    if (sp.degenerate) return;
    const Scatter sc = scatter(glm::normalize(ray.dir), sp, o, params_.refract_exits);
    const glm::vec3 w[2] = {src.weight[i] * sc.reflect_weight, src.weight[i] * sc.refract_weight};
    const glm::vec3 dir[2] = {sc.reflect_dir, sc.refract_dir};
    const glm::vec3 side[2] = {sc.incident_side, -sc.incident_side};
    for (int k = 0; k < 2; ++k) {
      if (!want[k] || !(max_component(w[k]) >= params_.min_throughput) || !any_positive(w[k])) continue;
      Ray c;
      c.org = offset_origin(sp.p, side[k], diagonal_, params_.ray_offset_scale);
      c.dir = dir[k];
      c.tnear = 0.f;
      c.tfar = kInfinity;
      kids.ray[k][node] = c;
      kids.weight[k][node] = w[k];
    }
  });
  return kids;
}

RayTreeSet WhittedTracer::stack_by_layer(const RayTree& tree, const std::vector<std::size_t>& sources, RayType type,
                                         int level, const std::vector<Ray>& kid_ray,
                                         const std::vector<glm::vec3>& kid_weight) const {
  const std::size_t P = tree.pixels();
  // The nodes of pixel p: layer l of every source set, in order.
  auto for_pixel_nodes = [&](std::size_t p, auto&& f) {
    std::size_t off = 0;
    for (std::size_t s : sources) {
      const RayTreeSet& src = tree.sets[s];
      for (int l = 0; l < src.layers; ++l) f(off + std::size_t(l) * P + p);
      off += src.rays.rays.size();
    }
  };
  std::vector<std::uint32_t> count(P, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, P, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p)
      for_pixel_nodes(p, [&](std::size_t node) { count[p] += kid_ray[node].active() ? 1u : 0u; });
  });
  const std::uint32_t layers = std::max<std::uint32_t>(1, *std::max_element(count.begin(), count.end()));
  RayTreeSet out = make_set(type, level, tree.width, tree.height, int(layers));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, P, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      std::size_t rank = 0;
      for_pixel_nodes(p, [&](std::size_t node) {
        if (!kid_ray[node].active()) return;
        out.rays.rays[rank * P + p] = kid_ray[node];
        out.weight[rank * P + p] = kid_weight[node];
        ++rank;
      });
    }
  });
  out.active = out.rays.active_count();
  return out;
}

int WhittedTracer::add_next_bounce(RayTree& tree, int level, const RayTreeResults& feed) const {
  if (level >= params_.max_depth) return 0;
  const bool want[2] = {params_.reflection, params_.refraction};
  if (!want[0] && !want[1]) return 0;
  const std::vector<std::size_t> sources = closest_sets(tree, level);
  const Children kids = scatter_children(tree, sources, feed);
  int added = 0;
  for (int k = 0; k < 2; ++k) {
    if (!want[k]) continue;
    const RayType type = k == 0 ? RayType::reflection : RayType::refraction;
    tree.sets.push_back(stack_by_layer(tree, sources, type, level, kids.ray[k], kids.weight[k]));
    ++added;
  }
  return added;
}

RayTree WhittedTracer::trace(RayCaster& setup, const PinholeCamera& camera, RayTree tree,
                             RayTreeResults* setup_results) const {
  RayTreeResults own;
  RayTreeResults& feed = setup_results ? *setup_results : own;
  feed = RayTreeResults{};
  std::size_t done = 0;  // sets answered so far
  for (int level = 0;; ++level) {
    // One bounce: the hits at this level (the closest-hit sets not yet answered), the shadow rays
    // at those hits, then the reflection and refraction rays that leave them.
    FrameStats ignored;
    for (; done < tree.sets.size(); ++done)
      if (!tree.sets[done].occlusion()) trace_set(setup, camera, tree, done, feed, ignored);
    const int shadow = add_shadow_set(tree, level, feed);
    if (shadow >= 0 && setup_results) trace_set(setup, camera, tree, std::size_t(shadow), feed, ignored);
    done = tree.sets.size();
    if (add_next_bounce(tree, level, feed) == 0) break;
  }
  add_sampled_sets(tree, *scene_, feed, params_.sampled, params_.ray_offset_scale);
  feed.resize_for(tree);
  return tree;
}

RgbImage WhittedTracer::composite(const RayTree& tree, const RayTreeResults& results) const {
  RgbImage img;
  img.width = tree.width;
  img.height = tree.height;
  const std::size_t P = tree.pixels();
  img.pixels.assign(P, glm::vec3(0.f));
  std::vector<std::size_t> sets;
  for (std::size_t s = 0; s < tree.sets.size(); ++s) {
    if (tree.sets[s].occlusion() || tree.sets[s].sampled()) continue;
    hits_of(results, tree, s);
    const int sh = tree.sets[s].shadow_set;
    if (sh >= 0 && (std::size_t(sh) >= results.occluded.size() ||
                    results.occluded[std::size_t(sh)].size() != tree.sets[std::size_t(sh)].rays.rays.size()))
      throw std::invalid_argument("WhittedTracer: the results lack the occlusion of a shadow set");
    sets.push_back(s);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, P, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      glm::vec3 c(0.f);
      for (std::size_t s : sets) {
        const RayTreeSet& set = tree.sets[s];
        const std::vector<Hit>& hits = results.hits[s];
        for (int l = 0; l < set.layers; ++l) {
          const std::size_t i = std::size_t(l) * P + p;
          const Ray& ray = set.rays.rays[i];
          if (!ray.active()) continue;
          const Hit& h = hits[i];
          if (!h.hit()) {
            c += set.weight[i] * (set.type == RayType::primary ? params_.background : params_.environment);
            continue;
          }
          const std::uint32_t mid = scene_->material_ids[h.prim];
          const SurfacePoint sp = surface_point(*scene_, h, ray.org);
          bool lit;
          if (set.shadow_set >= 0) {
            const RayTreeSet& shadow = tree.sets[std::size_t(set.shadow_set)];
            const std::size_t j = set.shadow_offset + i;
            lit = shadow.rays.rays[j].active() && results.occluded[std::size_t(set.shadow_set)][j] == 0;
          } else {
            lit = faces_light(sp, light_);
          }
          const glm::vec3 local = glm::clamp(phong(scene_->materials[mid], sp, light_, params_.ambient, lit),
                                             glm::vec3(0.f), glm::vec3(1.f));
          c += set.weight[i] * optics_[mid].direct * local;
        }
      }
      img.pixels[p] = glm::clamp(c, glm::vec3(0.f), glm::vec3(1.f));
    }
  });
  return img;
}

}  // namespace oqbench
