#pragma once
// Embree packets of one width as the reference tracers fill them: the packet types and entry points
// of widths 1 (the single-ray API as a packet of one lane), 4, 8 and 16, the two kinds of casts
// (closest hit, any hit), the ray sources (camera rays made on the fly, an image of rays), and
// fill_block, which fills one block of pixels into a packet.
//
// Every lane of a packet is written, the masked ones too: a masked lane holds a disabled ray
// (Ray::inactive(): origin 0, unit direction, tnear 0 > tfar -1, Embree's rule for inactive rays
// of a stream). Embree reads masked lanes (its packet kernels emulate a width they lack as several
// narrower packets and check every lane's ray with RayK::valid under assertions), so a lane left
// as stack garbage aborts the process on some CPUs (AVX2: rtcIntersect16 as two 8-wide halves).
//
// An active ray must be one Embree accepts (RayK::valid): |origin| and |direction| components
// within FLT_LARGE (1.844e18), tnear and tfar not NaN. ImageSource throws std::runtime_error
// naming the pixel rather than let Embree's assertion abort; the inputs that could make such a ray (a scene,
// a camera, a light too far out) are refused before (renderer/core/coordinate_range.hpp).
#include "reference/screen_tiles.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace oqbench {

// Embree's FLT_LARGE: the largest |origin| or |direction| component of a valid ray.
inline constexpr float kEmbreeLargestCoordinate = 1.844e18f;

// Packet types and entry points of one width, and the pixel block it covers (lane = dy * kW + dx).
// Width 1 is the single-ray API (rtcIntersect1 / rtcOccluded1) as a packet of one lane.
template <int N>
struct Packet;
template <>
struct Packet<1> {
  using Ray = RTCRay;
  using RayHit = RTCRayHit;
  static constexpr int kW = 1, kH = 1;
  static void intersect(const int*, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect1(s, c, r); }
  static void occluded(const int*, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded1(s, c, r); }
};
// Widths 4, 8 and 16: Embree's packet types and entry points of that width, and the block.
template <typename RayK, typename RayHitK, int W, int H,
          void (*IntersectK)(const int*, RTCScene, RTCIntersectContext*, RayHitK*),
          void (*OccludedK)(const int*, RTCScene, RTCIntersectContext*, RayK*)>
struct PacketOfWidth {
  using Ray = RayK;
  using RayHit = RayHitK;
  static constexpr int kW = W, kH = H;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { IntersectK(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { OccludedK(v, s, c, r); }
};
template <>
struct Packet<4> : PacketOfWidth<RTCRay4, RTCRayHit4, 2, 2, rtcIntersect4, rtcOccluded4> {};
template <>
struct Packet<8> : PacketOfWidth<RTCRay8, RTCRayHit8, 4, 2, rtcIntersect8, rtcOccluded8> {};
template <>
struct Packet<16> : PacketOfWidth<RTCRay16, RTCRayHit16, 4, 4, rtcIntersect16, rtcOccluded16> {};

// Lane i of a packet (SoA; the single ray for N = 1) from a Ray.
template <int N>
inline void set_lane(typename Packet<N>::Ray& p, int i, const Ray& r) {
  if constexpr (N == 1) {
    (void)i;
    p = RTCRay{r.org.x, r.org.y, r.org.z, r.tnear, r.dir.x, r.dir.y, r.dir.z, 0.f, r.tfar, 0xFFFFFFFFu, 0, 0};
  } else {
    p.org_x[i] = r.org.x;
    p.org_y[i] = r.org.y;
    p.org_z[i] = r.org.z;
    p.tnear[i] = r.tnear;
    p.dir_x[i] = r.dir.x;
    p.dir_y[i] = r.dir.y;
    p.dir_z[i] = r.dir.z;
    p.time[i] = 0.f;
    p.tfar[i] = r.tfar;
    p.mask[i] = 0xFFFFFFFFu;
    p.id[i] = 0;
    p.flags[i] = 0;
  }
}

// Whether Embree accepts r (RayK::valid).
inline bool embree_valid(const Ray& r) {
  const auto in = [](float c) { return std::fabs(c) <= kEmbreeLargestCoordinate; };
  return in(r.org.x) && in(r.org.y) && in(r.org.z) && in(r.dir.x) && in(r.dir.y) && in(r.dir.z) &&
         !std::isnan(r.tnear) && !std::isnan(r.tfar);
}

inline Hit to_hit(float t, unsigned geom, unsigned prim, float u, float v) {
  if (geom == RTC_INVALID_GEOMETRY_ID) return Hit{};
  return Hit{t, prim, u, v};
}

// The two kinds of casts: what a packet holds, how it is cast, a lane's answer, and the answer of
// a pixel without an active ray.
template <int N>
struct ClosestHits {
  using P = Packet<N>;
  using Buffer = typename P::RayHit;
  using Result = Hit;
  static void set(Buffer& b, int i, const Ray& r) {
    set_lane<N>(b.ray, i, r);
    if constexpr (N == 1)
      b.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    else
      b.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  static void cast(const int* valid, RTCScene s, RTCIntersectContext* c, Buffer& b) { P::intersect(valid, s, c, &b); }
  static Hit get(const Buffer& b, int i) {
    if constexpr (N == 1) {
      (void)i;
      return to_hit(b.ray.tfar, b.hit.geomID, b.hit.primID, b.hit.u, b.hit.v);
    } else {
      return to_hit(b.ray.tfar[i], b.hit.geomID[i], b.hit.primID[i], b.hit.u[i], b.hit.v[i]);
    }
  }
  static Hit none() { return Hit{}; }
};

// Any hit: Embree sets tfar = -inf for an occluded ray (tfar >= tnear >= 0 otherwise).
template <int N>
struct AnyHits {
  using P = Packet<N>;
  using Buffer = typename P::Ray;
  using Result = std::uint8_t;
  static void set(Buffer& b, int i, const Ray& r) { set_lane<N>(b, i, r); }
  static void cast(const int* valid, RTCScene s, RTCIntersectContext* c, Buffer& b) { P::occluded(valid, s, c, &b); }
  static std::uint8_t get(const Buffer& b, int i) {
    if constexpr (N == 1) {
      (void)i;
      return b.tfar < 0.f ? 1 : 0;
    } else {
      return b.tfar[i] < 0.f ? 1 : 0;
    }
  }
  static std::uint8_t none() { return 0; }
};

// A ray source gives the ray of pixel (x, y) and whether it is active.
// Camera rays made on the fly (the camera is checked at set-up, so they are valid).
struct PrimarySource {
  const PinholeCamera& camera;
  glm::vec3 eye;
  bool operator()(int x, int y, Ray& r) const {
    r.org = eye;
    r.dir = camera.direction(x, y);
    r.tnear = 0.f;
    r.tfar = kInfinity;
    return true;
  }
};

// Pixel (x, y) of an image of rays: active rays are checked (embree_valid).
struct ImageSource {
  const RayImage& image;
  bool operator()(int x, int y, Ray& r) const {
    r = image.at(x, y);
    if (!r.active()) return false;
    if (!embree_valid(r)) [[unlikely]]
      throw std::runtime_error("Embree: the ray of pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                               ") is outside what Embree accepts (a coordinate beyond 1.8e18, or NaN)");
    return true;
  }
};

// Fills the block of pixels at (bx, by) of tile t into `packet`: lane i is pixel
// (bx + i % kW, by + i / kW). A lane of a pixel inside the tile with an active ray gets that ray
// and valid[i] = -1; every other lane gets Ray::inactive() and valid[i] = 0, and its pixel inside
// the tile gets Kind::none() in `out`. Returns whether any lane is active.
template <typename Kind, typename Source>
bool fill_block(typename Kind::Buffer& packet, int* valid, int bx, int by, const ScreenTile& t, int width,
                const Source& src, std::span<typename Kind::Result> out) {
  using P = typename Kind::P;
  constexpr int N = P::kW * P::kH;
  static const Ray off = Ray::inactive();  // finite, and tnear 0 > tfar -1
  Ray r;
  bool any = false;
  for (int i = 0; i < N; ++i) {
    const int x = bx + i % P::kW, y = by + i / P::kW;
    const bool inside = x < t.x1 && y < t.y1;
    const bool on = inside && src(x, y, r);
    valid[i] = on ? -1 : 0;
    Kind::set(packet, i, on ? r : off);
    if (inside && !on) out[std::size_t(y) * std::size_t(width) + std::size_t(x)] = Kind::none();
    any = any || on;
  }
  return any;
}

}  // namespace oqbench
