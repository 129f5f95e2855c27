#include "renderer/oq/passes/ray_textures.hpp"

#include "renderer/gl/gl_error.hpp"
#include "renderer/oq/pairing/active_pixel_table.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace oqbench::oq {

void RayTextures::reserve(int width, int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("RayTextures: empty ray image");
  if (origin_ && width <= origin_.width() && height <= origin_.height()) return;
  const int w = std::max(width, origin_ ? origin_.width() : 0);
  const int h = std::max(height, origin_ ? origin_.height() : 0);
  const GpuPoolScope pool(GpuPool::rays);
  origin_ = GlTexture2D(w, h, TextureFormat::RGBA32F, "ray origins");
  direction_ = GlTexture2D(w, h, TextureFormat::RGBA32F, "ray directions");
}

void RayTextures::upload(const RayImage& rays) {
  if (rays.rays.size() != std::size_t(rays.width) * std::size_t(rays.height) || rays.width < 1)
    throw std::invalid_argument("RayTextures: the ray image holds " + std::to_string(rays.rays.size()) + " rays for " +
                                std::to_string(rays.width) + "x" + std::to_string(rays.height));
  reserve(rays.width, rays.height);
  org_.resize(rays.rays.size() * 4);
  dir_.resize(rays.rays.size() * 4);
  for (std::size_t i = 0; i < rays.rays.size(); ++i) {
    const Ray& r = rays.rays[i];
    // The shaders see a ray as active exactly when ray_is_castable() does.
    const bool castable = ray_is_castable(r);
    org_[4 * i + 0] = r.org.x;
    org_[4 * i + 1] = r.org.y;
    org_[4 * i + 2] = r.org.z;
    org_[4 * i + 3] = castable ? r.tnear : 0.f;
    dir_[4 * i + 0] = r.dir.x;
    dir_[4 * i + 1] = r.dir.y;
    dir_[4 * i + 2] = r.dir.z;
    dir_[4 * i + 3] = castable ? r.tfar : -1.f;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(origin_.id(), 0, 0, 0, rays.width, rays.height, GL_RGBA, GL_FLOAT, org_.data());
  glTextureSubImage2D(direction_.id(), 0, 0, 0, rays.width, rays.height, GL_RGBA, GL_FLOAT, dir_.data());
  gl_check("uploading rays");
}

RayTextures& RayTexturePool::get(RayType ray_type, int bounce) {
  if (bounce < 0) throw std::invalid_argument("RayTexturePool: negative bounce");
  return pairs_[{ray_type, bounce & 1}];
}

}  // namespace oqbench::oq
