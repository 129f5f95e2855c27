#include "reference/embree_caster.hpp"

#include "renderer/core/stopwatch.hpp"
#include "reference/embree_device.hpp"
#include "reference/ftz_daz.hpp"
#include "reference/screen_tiles.hpp"

#include <tbb/blocked_range.h>

#include <stdexcept>

namespace oqbench {

namespace {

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
template <>
struct Packet<4> {
  using Ray = RTCRay4;
  using RayHit = RTCRayHit4;
  static constexpr int kW = 2, kH = 2;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded4(v, s, c, r); }
};
template <>
struct Packet<8> {
  using Ray = RTCRay8;
  using RayHit = RTCRayHit8;
  static constexpr int kW = 4, kH = 2;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(v, s, c, r); }
};
template <>
struct Packet<16> {
  using Ray = RTCRay16;
  using RayHit = RTCRayHit16;
  static constexpr int kW = 4, kH = 4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(v, s, c, r); }
};

// Lane i of a packet (SoA; the single ray for N = 1) from a Ray; rays of masked lanes are left as
// they are (Embree ignores them).
template <int N>
void set_lane(typename Packet<N>::Ray& p, int i, const Ray& r) {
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

Hit to_hit(float t, unsigned geom, unsigned prim, float u, float v) {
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

struct ImageSource {
  const RayImage& image;
  bool operator()(int x, int y, Ray& r) const {
    r = image.at(x, y);
    return r.active();
  }
};

// The one packet loop: one tile in blocks of kW x kH pixels, a lane per pixel. Lanes outside the
// tile or without an active ray are masked off (their pixels get Kind::none()); a block without an
// active lane is not cast.
template <typename Kind, typename Source>
void cast_tile(RTCScene scene, RTCIntersectContext* ctx, const ScreenTile& t, int width, const Source& src,
               std::span<typename Kind::Result> out) {
  using P = typename Kind::P;
  constexpr int N = P::kW * P::kH;
  alignas(64) typename Kind::Buffer packet;
  alignas(64) int valid[N];
  Ray r;
  auto pixel = [width](int x, int y) { return std::size_t(y) * std::size_t(width) + std::size_t(x); };
  for (int by = t.y0; by < t.y1; by += P::kH)
    for (int bx = t.x0; bx < t.x1; bx += P::kW) {
      bool any = false;
      for (int i = 0; i < N; ++i) {
        const int x = bx + i % P::kW, y = by + i / P::kW;
        const bool inside = x < t.x1 && y < t.y1;
        const bool on = inside && src(x, y, r);
        valid[i] = on ? -1 : 0;
        if (on)
          Kind::set(packet, i, r);
        else if (inside)
          out[pixel(x, y)] = Kind::none();
        any = any || on;
      }
      if (!any) continue;
      Kind::cast(valid, scene, ctx, packet);
      for (int i = 0; i < N; ++i)
        if (valid[i]) out[pixel(bx + i % P::kW, by + i / P::kW)] = Kind::get(packet, i);
    }
}

template <typename F>
void for_each_tile(int width, int height, const F& body) {
  const ScreenTiles tiles(width, height);
  parallel_for_ftz_daz(tbb::blocked_range<int>(0, tiles.count()), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) body(tiles[i]);
  });
}

// A whole image of one kind, tiles in parallel, with the packet width the caster was made with.
template <template <int> class Kind, typename Source>
void cast_image(int packet_width, RTCScene scene, RTCIntersectContextFlags flags, int width, int height,
                const Source& src, std::span<typename Kind<1>::Result> out) {
  for_each_tile(width, height, [&](const ScreenTile& t) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = flags;
    switch (packet_width) {
      case 1: cast_tile<Kind<1>>(scene, &ctx, t, width, src, out); break;
      case 4: cast_tile<Kind<4>>(scene, &ctx, t, width, src, out); break;
      case 8: cast_tile<Kind<8>>(scene, &ctx, t, width, src, out); break;
      default: cast_tile<Kind<16>>(scene, &ctx, t, width, src, out); break;
    }
  });
}

void require_size(std::size_t got, int width, int height, const char* what) {
  if (width < 0 || height < 0 || got != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument(std::string("EmbreeCaster: ") + what + " span does not match the image size");
}

}  // namespace

EmbreeCaster::EmbreeCaster(int packet_width, bool robust) : packet_width_(packet_width), robust_(robust) {
  if (packet_width != 1 && packet_width != 4 && packet_width != 8 && packet_width != 16)
    throw std::invalid_argument("EmbreeCaster: packet width must be 1, 4, 8 or 16");
}

std::string EmbreeCaster::name() const {
  return packet_width_ == 1 ? "embree-single" : "embree-packet" + std::to_string(packet_width_);
}

void EmbreeCaster::build(const Scene& scene) {
  const Stopwatch start;
  scene_ = EmbreeScene(scene, robust_);
  build_ms_ = start.ms();
}

std::map<std::string, double> EmbreeCaster::build_info() const {
  return {{"embree_build_ms", build_ms_},
          {"embree_triangles", double(scene_.triangles())},
          {"embree_degenerate_triangles", double(scene_.degenerate())},
          {"embree_packet_width", double(packet_width_)},
          {"embree_robust", robust_ ? 1.0 : 0.0}};
}

void EmbreeCaster::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  require_size(hits.size(), camera.width(), camera.height(), "hits");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<ClosestHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_COHERENT, camera.width(),
                          camera.height(), PrimarySource{camera, camera.origin()}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_closest(RaySet /*set: no state per set*/, const RayImage& rays, std::span<Hit> hits,
                                 FrameStats& stats) {
  require_size(rays.rays.size(), rays.width, rays.height, "rays");
  require_size(hits.size(), rays.width, rays.height, "hits");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<ClosestHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, rays.width,
                          rays.height, ImageSource{rays}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_occluded(RaySet /*set: no state per set*/, const RayImage& rays,
                                  std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_size(rays.rays.size(), rays.width, rays.height, "rays");
  require_size(occluded.size(), rays.width, rays.height, "occluded");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<AnyHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, rays.width, rays.height,
                      ImageSource{rays}, occluded);
  stats.cast_ms = start.ms();
}

}  // namespace oqbench
