#pragma once
// The bare Embree loop's kernel (`oqbench embree-loop`, bench/embree_loop.hpp): a camera's primary
// rays cast with nothing of the harness around them, so that the harness's embree-packet16 can be
// held against what Embree reaches by itself.
//
// Same rays, tiles and flags as embree-packet16: the scene built by EmbreeScene ([reference]
// embree_robust, high build quality), PinholeCamera::direction for every pixel, 16x16 tiles
// (ScreenTiles) in a tbb::parallel_for, 4x4 pixel blocks cast with rtcIntersect16 under
// RTC_INTERSECT_CONTEXT_FLAG_COHERENT, FTZ/DAZ in every task. Its own loop is written out here
// (reference/embree_loop_kernel.cpp), not shared with EmbreeCaster.
#include "reference/screen_tiles.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/scene.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace oqbench {

class EmbreeScene;

class EmbreeLoopKernel {
 public:
  // Builds `scene` for Embree on embree_device(isa) (robust: [reference] embree_robust), for
  // images of width x height. Throws InputError for a bad ISA, std::runtime_error from Embree.
  EmbreeLoopKernel(const Scene& scene, bool robust, std::string_view isa, int width, int height);
  ~EmbreeLoopKernel();
  EmbreeLoopKernel(const EmbreeLoopKernel&) = delete;
  EmbreeLoopKernel& operator=(const EmbreeLoopKernel&) = delete;

  // Casts the primary ray of every pixel of `camera` (width x height as constructed), keeping each
  // hit's distance and primitive id; returns the rays that hit something.
  std::uint64_t cast(const PinholeCamera& camera);
  // The last cast's answers, per pixel in row-major order: the hit distance and the primitive id
  // (~0u where the ray hit nothing). For the tests that hold the loop against embree-packet16.
  std::span<const float> distances() const { return t_; }
  std::span<const unsigned> primitives() const { return prim_; }

 private:
  std::unique_ptr<EmbreeScene> scene_;
  ScreenTiles tiles_;
  std::vector<float> t_;
  std::vector<unsigned> prim_;
};

}  // namespace oqbench
