#include "evaluation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oqbench {

double hit_agreement(std::span<const Hit> a, std::span<const Hit> b) {
  if (a.size() != b.size()) throw std::logic_error("hit_agreement: sizes differ");
  if (a.empty()) return 1.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += same_hit(a[i], b[i]) ? 1 : 0;
  return double(same) / double(a.size());
}

double triangle_agreement(std::span<const Hit> a, std::span<const Hit> b) {
  if (a.size() != b.size()) throw std::logic_error("triangle_agreement: sizes differ");
  if (a.empty()) return 1.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i].prim == b[i].prim ? 1 : 0;
  return double(same) / double(a.size());
}

namespace {
template <class Same>
double agreement_over(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active,
                      Same same) {
  if (a.size() != b.size() || (!all_active && a.size() != rays.rays.size()))
    throw std::logic_error("agreement: sizes differ");
  std::size_t n = 0, agree = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!all_active && !rays.rays[i].active()) continue;
    ++n;
    agree += same(a[i], b[i]) ? 1 : 0;
  }
  return n ? double(agree) / double(n) : 1.0;
}
}  // namespace

double hit_agreement(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active) {
  return agreement_over(a, b, rays, all_active, [](const Hit& x, const Hit& y) { return same_hit(x, y); });
}

double triangle_agreement(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active) {
  return agreement_over(a, b, rays, all_active, [](const Hit& x, const Hit& y) { return x.prim == y.prim; });
}

bool same_hit(const Hit& a, const Hit& b) {
  if (a.prim == b.prim) return true;
  if (!a.hit() || !b.hit()) return false;
  return std::abs(a.t - b.t) <= kTieTolerance * std::max(a.t, b.t);
}

double shadow_agreement(const RayImage& rays, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  if (a.size() != rays.rays.size() || b.size() != rays.rays.size())
    throw std::logic_error("shadow_agreement: sizes differ");
  std::size_t active = 0, same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rays.rays[i].active()) continue;
    ++active;
    same += (a[i] != 0) == (b[i] != 0) ? 1 : 0;
  }
  return active ? double(same) / double(active) : 1.0;
}

HitErrors hit_errors(std::span<const Hit> a, std::span<const Hit> b, const RayImage& rays, bool all_active) {
  if (a.size() != b.size() || (!all_active && a.size() != rays.rays.size()))
    throw std::logic_error("hit_errors: sizes differ");
  HitErrors e;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!all_active && !rays.rays[i].active()) continue;
    if (!same_hit(a[i], b[i])) ++e.wrong_hits;
    if (!a[i].hit() || !b[i].hit()) continue;
    ++e.both_hit;
    const double ref = double(b[i].t);
    const double err = std::abs(double(a[i].t) - ref) / (ref > 0.0 ? ref : 1.0);
    e.t_rel_err_max = std::max(e.t_rel_err_max, err);
    sum += err;
  }
  if (e.both_hit) e.t_rel_err_mean = sum / double(e.both_hit);
  return e;
}

ShadowErrors shadow_errors(const RayImage& rays, std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  if (a.size() != rays.rays.size() || b.size() != rays.rays.size())
    throw std::logic_error("shadow_errors: sizes differ");
  std::size_t active = 0, acne = 0, leak = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rays.rays[i].active()) continue;
    ++active;
    acne += a[i] != 0 && b[i] == 0;
    leak += a[i] == 0 && b[i] != 0;
  }
  ShadowErrors e;
  if (active) {
    e.false_occlusion = double(acne) / double(active);
    e.false_light = double(leak) / double(active);
  }
  return e;
}

ShadowErrors lit_errors(std::span<const std::uint8_t> lit, int lit_width, int lit_height,
                        std::span<const std::uint8_t> reference_lit, std::span<const Hit> reference_primary,
                        int reference_width, int reference_height) {
  const std::size_t n = std::size_t(reference_width) * std::size_t(reference_height);
  if (lit.size() != std::size_t(lit_width) * std::size_t(lit_height) || reference_lit.size() != n ||
      reference_primary.size() != n)
    throw std::logic_error("lit_errors: sizes differ");
  std::size_t surface = 0, acne = 0, leak = 0;
  for (int y = 0; y < reference_height; ++y)
    for (int x = 0; x < reference_width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(reference_width) + std::size_t(x);
      if (!reference_primary[i].hit()) continue;
      ++surface;
      // The nearest pixel of the cast image: the one whose area holds this pixel's centre.
      const int lx = std::min(lit_width - 1, int((x + 0.5) * lit_width / reference_width));
      const int ly = std::min(lit_height - 1, int((y + 0.5) * lit_height / reference_height));
      const bool got = lit[std::size_t(ly) * std::size_t(lit_width) + std::size_t(lx)] != 0;
      const bool ref = reference_lit[i] != 0;
      acne += ref && !got;
      leak += !ref && got;
    }
  ShadowErrors e;
  if (surface) {
    e.false_occlusion = double(acne) / double(surface);
    e.false_light = double(leak) / double(surface);
  }
  return e;
}

std::vector<std::uint8_t> lit_pixels(const RayImage& shadow_rays, std::span<const std::uint8_t> occluded) {
  if (occluded.size() != shadow_rays.rays.size()) throw std::logic_error("lit_pixels: sizes differ");
  std::vector<std::uint8_t> lit(occluded.size());
  for (std::size_t i = 0; i < lit.size(); ++i) lit[i] = shadow_rays.rays[i].active() && occluded[i] == 0 ? 1 : 0;
  return lit;
}

double lit_agreement(const RayImage& rays, std::span<const std::uint8_t> occluded,
                     std::span<const std::uint8_t> reference_lit, std::span<const Hit> reference_primary) {
  const std::size_t n = rays.rays.size();
  if (occluded.size() != n || reference_lit.size() != n || reference_primary.size() != n)
    throw std::logic_error("lit_agreement: sizes differ");
  std::size_t counted = 0, same = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool active = rays.rays[i].active();
    if (!active && !reference_primary[i].hit()) continue;
    ++counted;
    same += (active && occluded[i] == 0) == (reference_lit[i] != 0) ? 1 : 0;
  }
  return counted ? double(same) / double(counted) : 1.0;
}

double rmse(const RgbImage& a, const RgbImage& b) {
  if (a.pixels.size() != b.pixels.size()) throw std::logic_error("rmse: sizes differ");
  if (a.pixels.empty()) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = double(a.pixels[i][c]) - double(b.pixels[i][c]);
      sum += d * d;
    }
  return std::sqrt(sum / (3.0 * double(a.pixels.size())));
}

double psnr_db(double e) { return e > 0.0 ? 20.0 * std::log10(1.0 / e) : std::numeric_limits<double>::infinity(); }

}  // namespace oqbench
