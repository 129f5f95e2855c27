#include "renderer/oq/pairing/active_pixel_table.hpp"

namespace oqbench::oq {

bool ray_is_castable(const Ray& r) { return r.tfar >= r.tnear && (r.dir.x != 0.f || r.dir.y != 0.f || r.dir.z != 0.f); }

void ActivePixelTable::set_all_active(int width, int height) {
  width_ = width;
  height_ = height;
  all_active_ = true;
  sat_.clear();
}

void ActivePixelTable::set_from_rays(const RayImage& rays) {
  width_ = rays.width;
  height_ = rays.height;
  all_active_ = false;
  const std::size_t stride = std::size_t(width_) + 1;
  sat_.assign(stride * (std::size_t(height_) + 1), 0);
  for (int y = 0; y < height_; ++y) {
    std::uint32_t row = 0;
    for (int x = 0; x < width_; ++x) {
      row += ray_is_castable(rays.at(x, y)) ? 1u : 0u;
      sat_[(std::size_t(y) + 1) * stride + std::size_t(x) + 1] =
          sat_[std::size_t(y) * stride + std::size_t(x) + 1] + row;
    }
  }
}

std::uint64_t ActivePixelTable::count(const ScreenPatch& p) const {
  if (p.empty()) return 0;
  if (all_active_) return std::uint64_t(p.pixels());
  const std::size_t stride = std::size_t(width_) + 1;
  auto at = [&](int x, int y) { return std::uint64_t(sat_[std::size_t(y) * stride + std::size_t(x)]); };
  return at(p.x1, p.y1) - at(p.x0, p.y1) - at(p.x1, p.y0) + at(p.x0, p.y0);
}

std::uint64_t ActivePixelTable::count_strided(const ScreenPatch& p, int k) const {
  if (k <= 1 || p.empty()) return count(p);
  const auto steps = [k](int n) { return std::uint64_t((n + k - 1) / k); };
  if (all_active_) return steps(p.width()) * steps(p.height());
  std::uint64_t n = 0;
  for (int y = p.y0; y < p.y1; y += k)
    for (int x = p.x0; x < p.x1; x += k) n += count(ScreenPatch{x, y, x + 1, y + 1});
  return n;
}

std::uint64_t ActivePixelTable::total() const { return count(ScreenPatch{0, 0, width_, height_}); }

}  // namespace oqbench::oq
