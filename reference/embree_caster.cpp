#include "reference/embree_caster.hpp"

#include "reference/embree_device.hpp"
#include "reference/embree_packet.hpp"
#include "reference/ftz_daz.hpp"
#include "reference/screen_tiles.hpp"
#include "renderer/core/stopwatch.hpp"

#include <tbb/blocked_range.h>

#include <stdexcept>

namespace oqbench {

namespace {

// The one packet loop: one tile in blocks of kW x kH pixels, a lane per pixel (fill_block). A
// block without an active lane is not cast.
template <typename Kind, typename Source>
void cast_tile(RTCScene scene, RTCIntersectContext* ctx, const ScreenTile& t, int width, const Source& src,
               std::span<typename Kind::Result> out) {
  using P = typename Kind::P;
  constexpr int N = P::kW * P::kH;
  alignas(64) typename Kind::Buffer packet;
  alignas(64) int valid[N];
  auto pixel = [width](int x, int y) { return std::size_t(y) * std::size_t(width) + std::size_t(x); };
  for (int by = t.y0; by < t.y1; by += P::kH)
    for (int bx = t.x0; bx < t.x1; bx += P::kW) {
      if (!fill_block<Kind>(packet, valid, bx, by, t, width, src, out)) continue;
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

}  // namespace

EmbreeCaster::EmbreeCaster(int packet_width, bool robust, std::string isa)
    : packet_width_(packet_width), robust_(robust), isa_(std::move(isa)) {
  if (packet_width != 1 && packet_width != 4 && packet_width != 8 && packet_width != 16)
    throw std::invalid_argument("EmbreeCaster: packet width must be 1, 4, 8 or 16");
  device_ = embree_device(isa_);  // InputError for an unknown ISA or one this CPU lacks
}

std::string EmbreeCaster::name() const {
  return packet_width_ == 1 ? "embree-single" : "embree-packet" + std::to_string(packet_width_);
}

void EmbreeCaster::build(const Scene& scene) {
  const Stopwatch start;
  scene_ = EmbreeScene(scene, robust_, device_);
  build_ms_ = start.ms();
}

std::map<std::string, double> EmbreeCaster::build_info() const {
  return {{"embree_build_ms", build_ms_},
          {"embree_triangles", double(scene_.triangles())},
          {"embree_degenerate_triangles", double(scene_.degenerate())},
          {"embree_packet_width", double(packet_width_)},
          {"embree_robust", robust_ ? 1.0 : 0.0},
          // What the built scene says of itself (rtcGetSceneFlags): RTC_SCENE_FLAG_ROBUST is 4.
          {"embree_scene_flags", double(rtcGetSceneFlags(scene_.handle()))},
          {"embree_packet_native", embree_native_width(device_, packet_width_) ? 1.0 : 0.0},
          {"embree_kernel_width", double(embree_kernel_width(device_, packet_width_))}};
}

std::map<std::string, std::string> EmbreeCaster::description() const {
  const int kernel = embree_kernel_width(device_, packet_width_);
  std::string packets = packet_width_ == 1 ? "single rays"
                        : kernel == packet_width_
                            ? std::to_string(packet_width_) + "-wide packets, native"
                            : std::to_string(packet_width_) + "-wide packets, emulated as " +
                                  std::to_string(packet_width_ / kernel) + " x " + std::to_string(kernel) + "-wide";
  return {{"embree_isa", isa_}, {"embree_isa_used", resolved_embree_isa(isa_)}, {"embree_packets", packets}};
}

void EmbreeCaster::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  require_image_span("EmbreeCaster", hits.size(), camera.width(), camera.height(), "hits");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<ClosestHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_COHERENT, camera.width(),
                          camera.height(), PrimarySource{camera, camera.origin()}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_closest(RaySet /*set: no state per set*/, const RayImage& rays, std::span<Hit> hits,
                                 FrameStats& stats) {
  require_image_span("EmbreeCaster", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("EmbreeCaster", hits.size(), rays.width, rays.height, "hits");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<ClosestHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, rays.width,
                          rays.height, ImageSource{rays}, hits);
  stats.cast_ms = start.ms();
}

void EmbreeCaster::trace_occluded(RaySet /*set: no state per set*/, const RayImage& rays,
                                  std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_image_span("EmbreeCaster", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("EmbreeCaster", occluded.size(), rays.width, rays.height, "occluded");
  if (!scene_.handle()) throw std::logic_error("EmbreeCaster: trace before build");
  const Stopwatch start;
  cast_image<AnyHits>(packet_width_, scene_.handle(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, rays.width, rays.height,
                      ImageSource{rays}, occluded);
  stats.cast_ms = start.ms();
}

}  // namespace oqbench
