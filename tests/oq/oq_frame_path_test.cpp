// The frame path (render_frame) against the ground truth, pixel by pixel: its image against
// truth's direct light with shadows, its lit/shadowed decisions against truth cast from the
// frame's own GPU-built shadow rays (the pairing) and against truth's decisions from its exact
// primary hits (the ray set-up on the GPU). On scenes with what Sibenik has: occluders between
// the light and the floors, surfaces seen through openings, distances up to 100 with near 0.01,
// two surfaces 5 mm apart far away.
#include "evaluation/frame_accuracy.hpp"
#include "evaluation/metrics.hpp"
#include "evaluation/side_by_side.hpp"
#include "oq_test_support.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/scene/default_room.hpp"
#include "renderer/scene/obj_loader.hpp"
#include "renderer/scene/test_scenes.hpp"
#include "test_images.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace oqbench::oq {
namespace {

struct FrameAccuracy {
  double psnr_db = 0.0;
  double shadow_agreement = 0.0;                    // frame rays: pairing vs truth on the same rays
  double shadow_agreement_exact = 0.0;              // frame decisions vs truth's from exact hits
  std::size_t lit_pixels = 0, shadowed_pixels = 0;  // truth's, to show the view has both
};

FrameAccuracy measure_frame(const Scene& scene, const CameraPose& pose, const glm::vec3& light, int w, int h,
                            OqParams params) {
  const PinholeCamera cam(pose, w, h);
  auto truth = test::truth_for(scene);
  const test::TruthDirect direct = test::truth_direct(scene, *truth, cam, light);
  const std::vector<Hit>& primary = direct.primary;
  const RayImage& exact = direct.shadows;
  const std::vector<std::uint8_t>& exact_occ = direct.occluded;
  const RgbImage expected = direct.image(scene, cam, light);

  OqMethod oq(params);
  oq.build(scene);
  FrameStats s;
  const RgbImage got = oq.render_frame(cam, light, s);
  const std::vector<std::uint8_t> truth_lit = lit_pixels(exact, exact_occ);
  const FrameShadowAgreement shadows = frame_shadow_agreement(oq, *truth, truth_lit, primary);

  if (const char* dir = std::getenv("OQ_TEST_IMAGE_DIR"))  // to look at: frame | truth
    oqbench::test::write_pfm(
        side_by_side(got, expected),
        std::filesystem::path(dir) / (scene.name + "-frame-" + std::to_string(int(params.frame_surface))));
  FrameAccuracy a;
  a.psnr_db = psnr_db(rmse(got, expected));
  a.shadow_agreement = shadows.own_rays;
  a.shadow_agreement_exact = shadows.exact;
  for (std::size_t i = 0; i < truth_lit.size(); ++i) {
    a.lit_pixels += truth_lit[i];
    a.shadowed_pixels += exact.rays[i].active() && exact_occ[i] ? 1 : 0;
  }
  std::printf("measured %s: psnr %.2f dB, shadow agreement %.6f, exact %.6f (lit %zu, shadowed %zu of %d)\n",
              scene.name.c_str(), a.psnr_db, a.shadow_agreement, a.shadow_agreement_exact, a.lit_pixels,
              a.shadowed_pixels, w * h);
  return a;
}

OqParams surface(FrameSurface f) {
  OqParams p = test::test_params();
  p.frame_surface = f;
  return p;
}

// Measured (llvmpipe and NVIDIA alike: the counts do not depend on timing): see each test.
TEST(OqFramePath, HallMatchesTruthPixelByPixel) {
  const Scene hall = make_arcade_hall();
  const FrameAccuracy a = measure_frame(hall, hall_camera_pose(), hall_light(), 256, 192, surface(FrameSurface::Exact));
  // The view has both lit and shadowed surfaces in quantity.
  EXPECT_GT(a.lit_pixels, 256u * 192u / 4);
  EXPECT_GT(a.shadowed_pixels, 256u * 192u / 10);
  // Measured: 1.000000 / 1.000000 / 59.7 dB (the 8-bit frame's quantisation: 59 dB at best).
  // Without the visibility pass: 0.999976 and 51.8 dB (rasterization and ray differ at edges).
  EXPECT_GE(a.shadow_agreement, 0.9999);
  EXPECT_GE(a.shadow_agreement_exact, 0.9999);
  EXPECT_GE(a.psnr_db, 57.0);
}

// The thesis's G-buffer surface (position from 24-bit depth): what it costs, measured, on the
// same view; the metrics must see it.
TEST(OqFramePath, GBufferSurfaceLossIsMeasured) {
  const Scene hall = make_arcade_hall();
  const FrameAccuracy exact =
      measure_frame(hall, hall_camera_pose(), hall_light(), 256, 192, surface(FrameSurface::Exact));
  const FrameAccuracy thesis =
      measure_frame(hall, hall_camera_pose(), hall_light(), 256, 192, surface(FrameSurface::GBuffer));
  // Measured: exact 1.0 / 59.7 dB, thesis 0.999662 / 43.4 dB (0.99954 / 42.2 dB before the eye-space
  // G-buffer).
  EXPECT_LT(thesis.shadow_agreement_exact, 0.9998);
  EXPECT_LT(thesis.psnr_db, exact.psnr_db - 5.0);
  // Its own rays are still cast right: the pairing is not what loses.
  EXPECT_GE(thesis.shadow_agreement, 0.9999);
}

TEST(OqFramePath, DefaultRoomMatchesTruth) {
  const Scene room = make_default_room();
  const FrameAccuracy a =
      measure_frame(room, default_room_camera(), default_room_light(), 256, 192, surface(FrameSurface::Exact));
  // Measured: 1.000000 / 1.000000 / 58.8 dB (without the visibility pass 0.999959 / 53.3 dB).
  EXPECT_GE(a.shadow_agreement, 0.9999);
  EXPECT_GE(a.shadow_agreement_exact, 0.9999);
  EXPECT_GE(a.psnr_db, 56.0);
}

TEST(OqFramePath, SibenikMatchesTruth) {
  const auto path = test::shared_scenes_dir() / "sibenik" / "sibenik.obj";
  OQ_REQUIRE_FILE(path);
  const Scene scene = load_obj(path);
  CameraPose pose;  // configs/sibenik.toml's view and light
  pose.position = {-17.5f, -12.5f, 0.f};
  pose.forward = glm::vec3(6.f, -9.5f, 0.f) - pose.position;
  pose.near = 0.01f;
  pose.far = 100.f;
  const FrameAccuracy a = measure_frame(scene, pose, {-6.f, -4.f, 0.f}, 256, 192, surface(FrameSurface::Exact));
  // Measured: 1.000000 / 0.999939 / 45.6 dB (a few pixels where rasterization and the ray differ
  // at an edge dominate the error: 8-bit quantisation alone would allow 59 dB; 54.8 dB at
  // 1024x768).
  EXPECT_GE(a.shadow_agreement, 0.9999);
  EXPECT_GE(a.shadow_agreement_exact, 0.9999);
  EXPECT_GE(a.psnr_db, 45.0);
}

}  // namespace
}  // namespace oqbench::oq
