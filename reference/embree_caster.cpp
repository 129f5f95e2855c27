#include "reference/embree_caster.hpp"

#include "renderer/core/stopwatch.hpp"
#include "reference/embree_device.hpp"
#include "reference/ftz_daz.hpp"
#include "reference/screen_tiles.hpp"

#include <tbb/blocked_range.h>

#include <stdexcept>

namespace oq {

namespace {

// Packet types and entry points of one width, and the pixel block it covers (lane = dy * kW + dx).
template <int N>
struct Packet;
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

// Lane i of a packet (SoA) from a Ray; rays of masked lanes are left as they are (Embree ignores them).
template <typename PacketRay>
void set_lane(PacketRay& p, int i, const Ray& r) {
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

void set_single(RTCRay& p, const Ray& r) {
  p = RTCRay{r.org.x, r.org.y, r.org.z, r.tnear, r.dir.x, r.dir.y, r.dir.z, 0.f, r.tfar, 0xFFFFFFFFu, 0, 0};
}

Hit to_hit(float t, unsigned geom, unsigned prim, float u, float v) {
  if (geom == RTC_INVALID_GEOMETRY_ID) return Hit{};
  return Hit{t, prim, u, v};
}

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

// Closest hits of one tile, N-wide packets (N = 1: single rays).
template <int N, typename Source>
void intersect_tile(RTCScene scene, RTCIntersectContext* ctx, const ScreenTile& t, int width, const Source& src,
                    std::span<Hit> hits) {
  Ray r;
  if constexpr (N == 1) {
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) {
        Hit& out = hits[std::size_t(y) * std::size_t(width) + std::size_t(x)];
        if (!src(x, y, r)) {
          out = Hit{};
          continue;
        }
        RTCRayHit rh;
        set_single(rh.ray, r);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, ctx, &rh);
        out = to_hit(rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v);
      }
  } else {
    using P = Packet<N>;
    alignas(64) typename P::RayHit rh;
    alignas(64) int valid[N];
    for (int by = t.y0; by < t.y1; by += P::kH)
      for (int bx = t.x0; bx < t.x1; bx += P::kW) {
        bool any = false;
        for (int i = 0; i < N; ++i) {
          const int x = bx + i % P::kW, y = by + i / P::kW;
          const bool on = x < t.x1 && y < t.y1 && src(x, y, r);
          valid[i] = on ? -1 : 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          if (on) set_lane(rh.ray, i, r);
          if (x < t.x1 && y < t.y1 && !on) hits[std::size_t(y) * std::size_t(width) + std::size_t(x)] = Hit{};
          any = any || on;
        }
        if (!any) continue;
        P::intersect(valid, scene, ctx, &rh);
        for (int i = 0; i < N; ++i) {
          if (!valid[i]) continue;
          const int x = bx + i % P::kW, y = by + i / P::kW;
          hits[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
              to_hit(rh.ray.tfar[i], rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i]);
        }
      }
  }
}

// Any-hit tests of one tile (Embree sets tfar = -inf for an occluded ray).
template <int N>
void occluded_tile(RTCScene scene, RTCIntersectContext* ctx, const ScreenTile& t, const RayImage& rays,
                   std::span<std::uint8_t> occluded) {
  const auto width = std::size_t(rays.width);
  if constexpr (N == 1) {
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) {
        const Ray& r = rays.at(x, y);
        std::uint8_t& out = occluded[std::size_t(y) * width + std::size_t(x)];
        if (!r.active()) {
          out = 0;
          continue;
        }
        RTCRay ray;
        set_single(ray, r);
        rtcOccluded1(scene, ctx, &ray);
        out = ray.tfar < 0.f ? 1 : 0;  // -inf when occluded; tfar >= tnear >= 0 otherwise
      }
  } else {
    using P = Packet<N>;
    alignas(64) typename P::Ray packet;
    alignas(64) int valid[N];
    for (int by = t.y0; by < t.y1; by += P::kH)
      for (int bx = t.x0; bx < t.x1; bx += P::kW) {
        bool any = false;
        for (int i = 0; i < N; ++i) {
          const int x = bx + i % P::kW, y = by + i / P::kW;
          const bool inside = x < t.x1 && y < t.y1;
          const bool on = inside && rays.at(x, y).active();
          valid[i] = on ? -1 : 0;
          if (on) set_lane(packet, i, rays.at(x, y));
          if (inside && !on) occluded[std::size_t(y) * width + std::size_t(x)] = 0;
          any = any || on;
        }
        if (!any) continue;
        P::occluded(valid, scene, ctx, &packet);
        for (int i = 0; i < N; ++i) {
          if (!valid[i]) continue;
          const int x = bx + i % P::kW, y = by + i / P::kW;
          occluded[std::size_t(y) * width + std::size_t(x)] = packet.tfar[i] < 0.f ? 1 : 0;
        }
      }
  }
}

template <typename F>
void for_each_tile(int width, int height, const F& body) {
  const ScreenTiles tiles(width, height);
  parallel_for_ftz_daz(tbb::blocked_range<int>(0, tiles.count()), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) body(tiles[i]);
  });
}

template <typename Source>
void intersect_image(int packet_width, RTCScene scene, RTCIntersectContextFlags flags, int width, int height,
                     const Source& src, std::span<Hit> hits) {
  for_each_tile(width, height, [&](const ScreenTile& t) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = flags;
    switch (packet_width) {
      case 1: intersect_tile<1>(scene, &ctx, t, width, src, hits); break;
      case 4: intersect_tile<4>(scene, &ctx, t, width, src, hits); break;
      case 8: intersect_tile<8>(scene, &ctx, t, width, src, hits); break;
      default: intersect_tile<16>(scene, &ctx, t, width, src, hits); break;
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
  intersect_image(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_COHERENT, camera.width(), camera.height(),
                  PrimarySource{camera, camera.origin()}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_closest(RaySet /*set: no state per set*/, const RayImage& rays, std::span<Hit> hits, FrameStats& stats) {
  require_size(rays.rays.size(), rays.width, rays.height, "rays");
  require_size(hits.size(), rays.width, rays.height, "hits");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  intersect_image(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, rays.width, rays.height,
                  ImageSource{rays}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_occluded(RaySet /*set: no state per set*/, const RayImage& rays, std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_size(rays.rays.size(), rays.width, rays.height, "rays");
  require_size(occluded.size(), rays.width, rays.height, "occluded");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  RTCScene scene = scene_.handle();
  const int pw = packet_width_;
  for_each_tile(rays.width, rays.height, [&](const ScreenTile& t) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    switch (pw) {
      case 1: occluded_tile<1>(scene, &ctx, t, rays, occluded); break;
      case 4: occluded_tile<4>(scene, &ctx, t, rays, occluded); break;
      case 8: occluded_tile<8>(scene, &ctx, t, rays, occluded); break;
      default: occluded_tile<16>(scene, &ctx, t, rays, occluded); break;
    }
  });
  stats.cast_ms = start.ms();
}

}  // namespace oq
