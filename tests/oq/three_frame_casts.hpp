#pragma once
// Three frames of one kind of ray through the OQ method (the camera moving after frame 1), for the
// tests of exact levers: a lever must give the same answers, bit for bit, as the method without it.
#include "oq_test_support.hpp"
#include "secondary_ray_builders.hpp"

#include <vector>

namespace oqbench::oq::test {

struct Cast {
  std::vector<std::vector<Hit>> hits;               // per frame (closest-hit casts)
  std::vector<std::vector<std::uint8_t>> occluded;  // per frame (any-hit casts)
  std::vector<FrameStats> stats;
};

enum class Kind { Primary, Shadow, Reflection };

// A camera at `position` looking at `target`.
inline PinholeCamera look_at(glm::vec3 position, glm::vec3 target, int w, int h, float fov = 55.f) {
  CameraPose pose;
  pose.position = position;
  pose.forward = target - position;
  pose.fov_y_deg = fov;
  return PinholeCamera(pose, w, h);
}

// Three frames of `kind` with `p`, the camera moving after frame 1.
inline Cast cast(const Scene& scene, const PinholeCamera& cam, const PinholeCamera& moved, Kind kind,
                 const OqParams& p) {
  OqMethod oq(p);
  oq.build(scene);
  const auto truth = kind == Kind::Primary ? nullptr : truth_for(scene);  // derives the secondary rays
  Cast c;
  for (int f = 0; f < 3; ++f) {
    const PinholeCamera& view = f < 2 ? cam : moved;
    const std::size_t n = std::size_t(view.width()) * std::size_t(view.height());
    FrameStats s;
    if (kind == Kind::Primary) {
      std::vector<Hit> h(n);
      oq.trace_primary(view, h, s);
      c.hits.push_back(std::move(h));
    } else {
      const RayImage eye = camera_rays(view);
      const std::vector<Hit> first = closest(*truth, eye);
      if (kind == Kind::Shadow) {
        const RayImage rays = shadow_rays_at(scene, eye, first, glm::vec3(0.4f, 1.1f, 0.3f));
        std::vector<std::uint8_t> o(n);
        oq.trace_occluded(RaySet{RayType::shadow, 0}, rays, o, s);
        c.occluded.push_back(std::move(o));
      } else {
        const RayImage rays = reflected(scene, eye, first);
        std::vector<Hit> h(n);
        oq.trace_closest(RaySet{RayType::reflection, 0}, rays, h, s);
        c.hits.push_back(std::move(h));
      }
    }
    c.stats.push_back(s);
  }
  return c;
}

// The hits of two casts are bit for bit the same (triangle, t, u, v), and so are the answers of
// any-hit casts; returns the number of rays that differ.
inline std::size_t differing_answers(const Cast& a, const Cast& b, std::size_t frame) {
  if (!a.occluded.empty()) return a.occluded[frame] == b.occluded[frame] ? 0 : 1;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.hits[frame].size(); ++i) {
    const Hit& x = a.hits[frame][i];
    const Hit& y = b.hits[frame][i];
    differ += !(x.prim == y.prim && std::bit_cast<std::uint32_t>(x.t) == std::bit_cast<std::uint32_t>(y.t) &&
                x.u == y.u && x.v == y.v);
  }
  return differ;
}

}  // namespace oqbench::oq::test
