#pragma once
// Rays as the pair shaders read them: two RGBA32F textures, (org, tnear) and (dir, tfar); rays
// that are not castable (inactive, zero direction) are stored with tnear 0, tfar -1.
//
// RayTexturePool keeps one pair per ray type and bounce parity (ping-pong) for the rays the OQ
// method's casts upload: the rays of bounce k + 1 always go into the other pair than those of
// bounce k, so uploading them never touches the textures a pass of bounce k still reads. (The frame
// path keeps its own GPU-built rays' pairs, by the same rule.)
#include "renderer/core/ray_image.hpp"
#include "renderer/core/ray_type.hpp"
#include "renderer/gl/gl_texture.hpp"

#include <map>
#include <utility>
#include <vector>

namespace oqbench::oq {

class RayTextures {
 public:
  // Makes room for width x height rays. Grows, never shrinks: sets of different sizes sharing a
  // pair (e.g. bounces with more or fewer layers) reuse the texels they need without reallocating.
  void reserve(int width, int height);
  // Stores `rays` in texels [0, width) x [0, height) (row y = image row y), reserving first.
  void upload(const RayImage& rays);

  const GlTexture2D& origin() const { return origin_; }
  const GlTexture2D& direction() const { return direction_; }
  int width() const { return origin_.width(); }
  int height() const { return origin_.height(); }

 private:
  GlTexture2D origin_, direction_;
  std::vector<float> org_, dir_;  // staging, reused
};

class RayTexturePool {
 public:
  // The pair of `ray_type` for `bounce` (parity bounce & 1), created on first use.
  RayTextures& get(RayType ray_type, int bounce);
  std::size_t size() const { return pairs_.size(); }
  void clear() { pairs_.clear(); }

 private:
  std::map<std::pair<RayType, int>, RayTextures> pairs_;
};

}  // namespace oqbench::oq
