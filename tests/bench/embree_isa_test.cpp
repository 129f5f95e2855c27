// Every Embree ISA this CPU runs ([reference] embree_isa), with every packet width, on every ray
// type against the ground truth, so that a machine with AVX-512 proves the AVX2 and SSE paths too
// (and an AVX2 machine its 16-wide packets, which Embree emulates there as two 8-wide halves).
// Images with masked lanes in the first block of a tile: the secondary sets' inactive pixels, and
// a mask that switches off the first pixel of every tile and a checkerboard. Masked lanes must
// hold a disabled ray: Embree's packet kernels read them (reference/embree_packet.hpp), and a
// lane left as stack garbage aborts the process in Embree's assertion.
#include "bench/config.hpp"
#include "evaluation/metrics.hpp"
#include "reference/embree_device.hpp"
#include "reference/embree_packet.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/core/errors.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/whitted/whitted_render.hpp"
#include "test_support.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <unistd.h>

namespace oqbench {
namespace {

const std::vector<std::string> kEmbree = {"embree-single", "embree-packet4", "embree-packet8", "embree-packet16"};

// The ISAs below "auto" that this CPU runs; sse4.2 and avx2 at least on any x86-64 CPU of the last
// decade (a CPU without them is reported, not silently passed).
std::vector<std::string> isas_to_test() {
  std::vector<std::string> v;
  for (const auto& isa : embree_isa_names())
    if (cpu_supports_embree_isa(isa)) v.push_back(isa);
  return v;
}

TEST(EmbreeIsa, NamesSupportAndNativeWidths) {
  EXPECT_THROW(embree_device("avx512skx"), InputError);  // Embree would take it silently as SSE2
  EXPECT_THROW(embree_device("foo"), InputError);
  const std::string best = cpu_embree_isa();
  std::printf("  this CPU runs Embree's kernels up to %s\n", best.c_str());
  EXPECT_TRUE(cpu_supports_embree_isa("sse4.2")) << "a CPU without SSE4.2 cannot prove the SSE path";
  EXPECT_TRUE(cpu_supports_embree_isa("avx2")) << "a CPU without AVX2 cannot prove the AVX2 path";
  if (!cpu_supports_embree_isa("avx512")) {
    try {
      embree_device("avx512");
      ADD_FAILURE() << "avx512 on a CPU without it must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not supported by this CPU"), std::string::npos) << e.what();
    }
  }
  // What Embree's devices report: 4 native everywhere, 8 from AVX, 16 only with AVX-512.
  for (const std::string& isa : isas_to_test()) {
    if (isa == "auto") continue;
    RTCDevice d = embree_device(isa);
    const bool avx = isa == "avx" || isa == "avx2" || isa == "avx512";
    EXPECT_TRUE(embree_native_width(d, 4)) << isa;
    EXPECT_EQ(embree_native_width(d, 8), avx) << isa;
    EXPECT_EQ(embree_native_width(d, 16), isa == "avx512") << isa;
    EXPECT_EQ(embree_kernel_width(d, 16), isa == "avx512" ? 16 : avx ? 8 : 4) << isa;
  }
  EXPECT_EQ(embree_device("auto"), embree_device("auto"));  // one device per ISA
  // auto is the CPU's best: the same native widths.
  for (int w : {4, 8, 16})
    EXPECT_EQ(embree_native_width(embree_device("auto"), w), embree_native_width(embree_device(best), w)) << w;
}

TEST(EmbreeIsa, DescriptionNamesEmulatedWidths) {
  for (const std::string& isa : isas_to_test()) {
    ReferenceOptions o;
    o.embree_isa = isa;
    const auto c = make_reference_caster("embree-packet16", o);
    const auto d = c->description();
    const auto info = c->build_info();
    const int kernel = embree_kernel_width(embree_device(isa), 16);
    EXPECT_EQ(d.at("embree_isa"), isa);
    EXPECT_EQ(d.at("embree_isa_used"), resolved_embree_isa(isa));
    EXPECT_EQ(info.at("embree_packet_native"), kernel == 16 ? 1.0 : 0.0) << isa;
    EXPECT_EQ(info.at("embree_kernel_width"), double(kernel)) << isa;
    const std::string want = kernel == 16
                                 ? "16-wide packets, native"
                                 : fmt::format("16-wide packets, emulated as {} x {}-wide", 16 / kernel, kernel);
    EXPECT_EQ(d.at("embree_packets"), want) << isa;
  }
}

// fill_block on a packet poisoned with NaN bytes: every lane is written, masked lanes with the
// disabled ray (finite, tnear > tfar), active lanes with their ray, and masked pixels get none().
template <typename Kind>
void expect_every_lane_written() {
  using P = typename Kind::P;
  constexpr int N = P::kW * P::kH;
  RayImage image(P::kW + 1, P::kH + 1);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      Ray r;
      r.org = glm::vec3(float(x), float(y), 1.f);
      r.dir = glm::vec3(0.f, 0.f, -1.f);
      r.tnear = 0.f;
      r.tfar = (x + y) % 2 == 0 ? 10.f : -1.f;  // a checkerboard of inactive rays, pixel (0, 0) active
      image.rays[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] = r;
    }
  const ImageSource src{image};
  // The tile ends inside the block (x1 = kW - 1 for kW > 1): lanes outside the tile too.
  const ScreenTile tile{0, 0, std::max(1, P::kW - 1), P::kH};
  std::vector<typename Kind::Result> out(image.rays.size(), typename Kind::Result{});
  alignas(64) typename Kind::Buffer packet;
  std::memset(static_cast<void*>(&packet), 0xFF, sizeof packet);  // NaN in every float
  alignas(64) int valid[N];
  EXPECT_TRUE(fill_block<Kind>(packet, valid, 0, 0, tile, image.width, src, std::span(out)));
  for (int i = 0; i < N; ++i) {
    const int x = i % P::kW, y = i / P::kW;
    const bool inside = x < tile.x1 && y < tile.y1;
    const Ray want = image.at(x, y);
    const bool on = inside && want.active();
    EXPECT_EQ(valid[i], on ? -1 : 0) << "lane " << i;
    // Read the lane back through a one-ray packet view: the ray Embree would see.
    float ox, oy, oz, dx, dy, dz, tn, tf;
    if constexpr (N == 1) {
      const RTCRay& r = [&]() -> const RTCRay& {
        if constexpr (std::is_same_v<typename Kind::Buffer, RTCRayHit>)
          return packet.ray;
        else
          return packet;
      }();
      ox = r.org_x, oy = r.org_y, oz = r.org_z, dx = r.dir_x, dy = r.dir_y, dz = r.dir_z, tn = r.tnear, tf = r.tfar;
    } else {
      const auto& r = [&]() -> const typename P::Ray& {
        if constexpr (std::is_same_v<typename Kind::Buffer, typename P::RayHit>)
          return packet.ray;
        else
          return packet;
      }();
      ox = r.org_x[i], oy = r.org_y[i], oz = r.org_z[i], dx = r.dir_x[i], dy = r.dir_y[i], dz = r.dir_z[i];
      tn = r.tnear[i], tf = r.tfar[i];
    }
    Ray seen;
    seen.org = {ox, oy, oz};
    seen.dir = {dx, dy, dz};
    seen.tnear = tn;
    seen.tfar = tf;
    EXPECT_TRUE(embree_valid(seen)) << "lane " << i << " holds a ray Embree rejects";
    EXPECT_TRUE(std::isfinite(ox) && std::isfinite(oy) && std::isfinite(oz) && std::isfinite(dx) && std::isfinite(dy) &&
                std::isfinite(dz) && std::isfinite(tn) && std::isfinite(tf))
        << "lane " << i;
    if (on) {
      EXPECT_EQ(seen.org, want.org) << "lane " << i;
      EXPECT_EQ(seen.tfar, want.tfar) << "lane " << i;
    } else {
      EXPECT_GT(tn, tf) << "masked lane " << i << " must be disabled (tnear > tfar)";
    }
  }
}

TEST(EmbreePacket, EveryLaneIsWrittenMaskedLanesDisabled) {
  expect_every_lane_written<ClosestHits<1>>();
  expect_every_lane_written<ClosestHits<4>>();
  expect_every_lane_written<ClosestHits<8>>();
  expect_every_lane_written<ClosestHits<16>>();
  expect_every_lane_written<AnyHits<4>>();
  expect_every_lane_written<AnyHits<8>>();
  expect_every_lane_written<AnyHits<16>>();
}

TEST(EmbreePacket, ARayEmbreeWouldRejectIsAnError) {
  auto c = make_reference_caster("embree-packet8");
  c->build(make_default_room(DefaultRoomParams{.object_triangles = 200}));
  RayImage rays(5, 3);
  for (auto& r : rays.rays) r = Ray{glm::vec3(0.5f), 0.f, glm::vec3(0.f, 0.f, -1.f), 10.f};
  rays.rays[7].org.x = 3e18f;  // beyond FLT_LARGE
  std::vector<Hit> hits(rays.rays.size());
  FrameStats s;
  try {
    c->trace_closest(RaySet{RayType::reflection, 0}, rays, hits, s);
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pixel (2, 1)"), std::string::npos) << e.what();
  }
}

// Ray tree and truth's answers for a view of the default room (mirror block, glass sphere, a knot
// of 3000 triangles) at an odd size, so tiles end inside blocks.
struct Fixture {
  Scene scene;
  WhittedTracer tracer;
  PinholeCamera camera;
  std::unique_ptr<RayCaster> truth;
  RayTree tree;
  RayTreeResults truth_results;
  RgbImage truth_own;

  static Scene room() {
    DefaultRoomParams p;
    p.object_triangles = 3000;
    return make_default_room(p);
  }
  static WhittedParams params() {
    WhittedParams w;
    w.max_depth = 3;
    return w;
  }
  Fixture()
      : scene(room()),
        tracer(scene, optical_properties(scene), default_room_light(), params()),
        camera(default_room_camera(), 93, 69) {
    truth = make_reference_caster("truth");
    truth->build(scene);
    tree = trace_ray_tree(*truth, tracer, camera);  // truth's rays: the same for every ISA
    truth_results = trace_tree(*truth, camera, tree);
    truth_own = render_whitted(*truth, tracer, camera);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// Agreement of closest hits: the same triangle, or the same point (a tie at a shared edge, where
// each ISA's traversal order picks its own triangle).
double hit_agreement(const std::vector<Hit>& a, const std::vector<Hit>& b, const RayImage& rays) {
  std::size_t n = 0, same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!rays.rays[i].active()) continue;
    ++n;
    same += a[i].prim == b[i].prim ||
            (a[i].hit() && b[i].hit() && std::abs(a[i].t - b[i].t) <= 1e-5f * std::max(1.f, b[i].t));
  }
  return n ? double(same) / double(n) : 1.0;
}

class EveryIsa : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryIsa, EveryWidthEveryRayTypeAgreesWithTruth) {
  const std::string isa = GetParam();
  if (!cpu_supports_embree_isa(isa)) GTEST_SKIP() << "this CPU does not run " << isa;
  const Fixture& f = fixture();
  std::size_t secondary = 0, inactive = 0;
  for (const RayTreeSet& s : f.tree.sets)
    if (!s.camera) {
      secondary += s.active;
      inactive += s.rays.rays.size() - s.active;
    }
  ASSERT_GT(secondary, 1000u) << "the view sees mirrors and glass";
  ASSERT_GT(inactive, 1000u) << "secondary images with masked lanes";
  ReferenceOptions o;
  o.embree_isa = isa;
  for (const std::string& name : kEmbree) {
    auto m = make_reference_caster(name, o);
    m->build(f.scene);
    // Every set of the shared tree: primary, shadow, reflection and refraction rays, each bounce.
    const RayTreeResults r = trace_tree(*m, f.camera, f.tree);
    double worst = 1.0;
    for (std::size_t i = 0; i < f.tree.sets.size(); ++i) {
      const RayTreeSet& s = f.tree.sets[i];
      const std::string what = fmt::format("{} isa={} {} bounce {}", name, isa, ray_type_name(s.type), s.bounce);
      if (s.occlusion()) {
        EXPECT_EQ(r.occluded[i], f.truth_results.occluded[i]) << what;  // measured: identical
      } else {
        // measured 1.0 on every set (ties at shared edges count); the bar is the Whitted tests'
        const double a = hit_agreement(r.hits[i], f.truth_results.hits[i], s.rays);
        worst = std::min(worst, a);
        EXPECT_GE(a, 0.9998) << what;
      }
    }
    // The frame's truth as the harness makes it: the setup tracer's own ray tree and image.
    const double own = psnr_db(rmse(render_whitted(*m, f.tracer, f.camera), f.truth_own));
    // measured 138.0 dB (SSE, AVX) to 141.5 dB (AVX2) here: float rounding of the Embree hits
    EXPECT_GE(own, 130.0) << name << " isa=" << isa << " on its own rays";
    const double shared = psnr_db(rmse(f.tracer.composite(f.tree, r), f.tracer.composite(f.tree, f.truth_results)));
    EXPECT_GE(shared, 130.0) << name << " isa=" << isa << " on the shared rays";  // measured 142.2-143.4 dB
    std::printf("  %-16s isa=%-7s own %6.1f dB  shared %6.1f dB  worst set agreement %.6f\n", name.c_str(), isa.c_str(),
                own, shared, worst);
  }
}

// The shadow rays of the tree with the first pixel of every 16x16 tile and a checkerboard switched
// off, so that the first block of every tile has masked lanes, cast with every width.
TEST_P(EveryIsa, MaskedLanesInTheFirstBlockOfEveryTile) {
  const std::string isa = GetParam();
  if (!cpu_supports_embree_isa(isa)) GTEST_SKIP() << "this CPU does not run " << isa;
  const Fixture& f = fixture();
  const RayTreeSet* shadow = nullptr;
  const RayTreeSet* primary = nullptr;
  for (const RayTreeSet& s : f.tree.sets) {
    if (!shadow && s.occlusion()) shadow = &s;
    if (!primary && s.camera) primary = &s;
  }
  ASSERT_TRUE(shadow && primary);
  RayImage rays = shadow->rays;
  for (int y = 0; y < rays.height; ++y)
    for (int x = 0; x < rays.width; ++x)
      if ((x % 16 == 0 && y % 16 == 0) || (x + y) % 3 == 0)
        rays.rays[std::size_t(y) * std::size_t(rays.width) + std::size_t(x)] = Ray::inactive();
  // Closest hits along the same rays (a ray image with masked lanes for rtcIntersect too).
  FrameStats st;
  std::vector<std::uint8_t> want(rays.rays.size());
  f.truth->trace_occluded(RaySet{RayType::shadow, 0}, rays, want, st);
  std::vector<Hit> want_hits(rays.rays.size());
  f.truth->trace_closest(RaySet{RayType::reflection, 0}, rays, want_hits, st);
  ReferenceOptions o;
  o.embree_isa = isa;
  for (const std::string& name : kEmbree) {
    auto m = make_reference_caster(name, o);
    m->build(f.scene);
    std::vector<std::uint8_t> occ(rays.rays.size(), 7);
    m->trace_occluded(RaySet{RayType::shadow, 0}, rays, occ, st);
    EXPECT_EQ(occ, want) << name << " isa=" << isa;
    std::vector<Hit> hits(rays.rays.size(), Hit{0.f, 12345u, 0.f, 0.f});
    m->trace_closest(RaySet{RayType::reflection, 0}, rays, hits, st);
    EXPECT_GE(hit_agreement(hits, want_hits, rays), 0.9998) << name << " isa=" << isa;
    for (std::size_t i = 0; i < rays.rays.size(); ++i)
      if (!rays.rays[i].active()) {
        ASSERT_FALSE(hits[i].hit()) << name << " isa=" << isa << " pixel " << i;
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Isa, EveryIsa, ::testing::Values("auto", "sse2", "sse4.2", "avx", "avx2", "avx512"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == '.') c = '_';
                           return n;
                         });

// The config key: known names only, an ISA this CPU lacks refused naming the key.
TEST(EmbreeIsa, ConfigKey) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("oq_embree_isa_{}", ::getpid());
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    const auto p = dir / "c.toml";
    std::ofstream(p) << text;
    return p;
  };
  EXPECT_EQ(load_config(write("[reference]\n"), {}).reference.embree_isa, "auto");
  EXPECT_EQ(load_config(write("[reference]\nembree_isa = \"sse4.2\"\n"), {}).reference.embree_isa, "sse4.2");
  try {
    load_config(write("[reference]\nembree_isa = \"avx512skx\"\n"), {});
    ADD_FAILURE() << "an unknown ISA must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.toml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("embree_isa"), std::string::npos) << e.what();
  }
  if (!cpu_supports_embree_isa("avx512")) {
    try {
      load_config(write("[reference]\nembree_isa = \"avx512\"\n"), {});
      ADD_FAILURE() << "an ISA this CPU lacks must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("this CPU does not run"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace oqbench
