// The sampled directions of the AO and diffuse rays (renderer/core/hemisphere_samples.hpp): the
// Halton (2, 3) points, the cosine-weighted warp held to its distribution by a chi-square test,
// the tangent frames at the axis-parallel and arbitrary normals, the per-pixel rotation, and the
// same bits for the same arguments (golden values).
#include "renderer/core/hemisphere_samples.hpp"
#include "renderer/core/sampled_rays.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace oqbench {
namespace {

TEST(HemisphereSamples, RadicalInverseAndTheFrameworksHaltonPoints) {
  EXPECT_DOUBLE_EQ(radical_inverse(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(radical_inverse(2, 2), 0.25);
  EXPECT_DOUBLE_EQ(radical_inverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(radical_inverse(6, 2), 0.375);
  EXPECT_NEAR(radical_inverse(1, 3), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(radical_inverse(2, 3), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(radical_inverse(3, 3), 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(radical_inverse(5, 3), 2.0 / 3.0 + 1.0 / 9.0, 1e-15);
  EXPECT_EQ(radical_inverse(0, 2), 0.0);
  // Sample 0 is point 1 (the framework skips the corner (0, 0)).
  EXPECT_EQ(halton23(0), glm::dvec2(0.5, radical_inverse(1, 3)));
  EXPECT_EQ(halton23(7), glm::dvec2(radical_inverse(8, 2), radical_inverse(8, 3)));
  for (int i = 0; i < 4096; ++i) {
    const glm::dvec2 u = halton23(i);
    ASSERT_TRUE(u.x > 0.0 && u.x < 1.0 && u.y > 0.0 && u.y < 1.0) << i;
  }
}

TEST(HemisphereSamples, CosineWarpIsOnTheUpperUnitHemisphere) {
  for (int i = 0; i < 1024; ++i) {
    const glm::dvec2 u = halton23(i);
    const glm::dvec3 d = cosine_hemisphere(u);
    EXPECT_NEAR(glm::length(d), 1.0, 1e-12) << i;
    EXPECT_GT(d.z, 0.0) << i;
    EXPECT_NEAR(d.z * d.z, 1.0 - u.x, 1e-12) << i;  // Malley: cos^2 theta = 1 - u.x
  }
}

std::vector<glm::vec3> test_normals() {
  std::vector<glm::vec3> n = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  n.push_back(glm::normalize(glm::vec3(1, 1, 1)));
  n.push_back(glm::normalize(glm::vec3(-0.3f, 0.9f, 1e-7f)));
  n.push_back(glm::normalize(glm::vec3(1e-6f, -1e-6f, 1.f)));  // nearly axis-parallel
  n.push_back(glm::normalize(glm::vec3(0.577f, 0.577f, 0.5774f)));
  return n;
}

TEST(HemisphereSamples, TangentFramesAreOrthonormalAtEveryNormal) {
  for (const glm::vec3& nf : test_normals())
    for (double angle : {0.0, 1.0, 3.14159, 6.2}) {
      const TangentFrame f = tangent_frame(glm::normalize(glm::dvec3(nf)), angle);
      EXPECT_NEAR(glm::length(f.t0), 1.0, 1e-12);
      EXPECT_NEAR(glm::length(f.t1), 1.0, 1e-12);
      EXPECT_NEAR(glm::dot(f.t0, f.n), 0.0, 1e-12);
      EXPECT_NEAR(glm::dot(f.t1, f.n), 0.0, 1e-12);
      EXPECT_NEAR(glm::dot(f.t0, f.t1), 0.0, 1e-12);
      EXPECT_GT(glm::dot(glm::cross(f.t0, f.t1), f.n), 0.999);  // right-handed
    }
}

TEST(HemisphereSamples, EveryDirectionLeavesOnTheNormalsSide) {
  for (const glm::vec3& n : test_normals())
    for (std::uint64_t pixel = 0; pixel < 64; ++pixel)
      for (int s = 0; s < 256; ++s) {
        const glm::vec3 d = sampled_direction(n, s, pixel, SampleSpec{});
        ASSERT_NEAR(glm::length(d), 1.f, 1e-6f);
        ASSERT_GT(glm::dot(d, n), 0.f) << "sample " << s << " pixel " << pixel;
      }
}

// Chi-square of directions about the normal over a 7 x 9 grid of (cos^2 theta, phi): uniform for
// the cosine-weighted hemisphere (cos^2 theta of a cosine-weighted direction is uniform on [0, 1)).
// Not a power-of-two grid: the base-2 Halton coordinate (cos^2 theta = 1 - u.x) lands exactly on
// dyadic bin edges, where float rounding would move points between bins.
double chi_square(const glm::vec3& n, int samples, int pixels, const SampleSpec& spec) {
  const TangentFrame f = tangent_frame(glm::normalize(glm::dvec3(n)), 0.0);
  constexpr int kC = 7, kPhi = 9;
  std::vector<double> bins(kC * kPhi, 0.0);
  for (int p = 0; p < pixels; ++p)
    for (int s = 0; s < samples; ++s) {
      const glm::dvec3 d(sampled_direction(n, s, std::uint64_t(p), spec));
      const double c = glm::dot(d, f.n);
      const double phi = std::atan2(glm::dot(d, f.t1), glm::dot(d, f.t0)) + std::numbers::pi;
      const int i = std::min(kC - 1, int(c * c * kC));
      const int j = std::min(kPhi - 1, int(phi / (2.0 * std::numbers::pi) * kPhi));
      bins[std::size_t(kPhi * i + j)] += 1.0;
    }
  const double expected = double(samples) * double(pixels) / double(kC * kPhi);
  double x2 = 0.0;
  for (double b : bins) x2 += (b - expected) * (b - expected) / expected;
  return x2;
}

TEST(HemisphereSamples, DirectionsAreCosineDistributedChiSquare) {
  // 1,024 samples x 128 pixels (each its own rotation), 63 bins: 62 degrees of freedom, whose 0.1%
  // critical value is 102.2. Measured: 6.94, the same at every normal (the directions in the
  // normal's own frame do not depend on it; Halton points are far more even than random ones, whose
  // chi-square would be near 62); a uniform (not cosine-weighted) hemisphere gives about 63,000.
  for (const glm::vec3& n : test_normals())
    EXPECT_LT(chi_square(n, 1024, 128, SampleSpec{}), 102.2) << n.x << " " << n.y << " " << n.z;
  // One pixel's 8,192 samples alone, unrotated: the Halton points are as even on their own.
  EXPECT_LT(chi_square({0, 0, 1}, 8192, 1, SampleSpec{1, false}), 102.2);
}

TEST(HemisphereSamples, RotationIsPerPixelAndSeededAndOffMeansOneSetForAll) {
  const glm::vec3 n(0, 1, 0);
  const SampleSpec off{1, false};
  for (int s = 0; s < 8; ++s) {
    EXPECT_EQ(sampled_direction(n, s, 0, off), sampled_direction(n, s, 977, off));  // every pixel the same
    EXPECT_NE(sampled_direction(n, s, 0, SampleSpec{}), sampled_direction(n, s, 1, SampleSpec{}));    // rotated apart
    EXPECT_NE(sampled_direction(n, s, 5, SampleSpec{1}), sampled_direction(n, s, 5, SampleSpec{2}));  // by the seed
  }
  // The rotation angles of many pixels cover [0, 2 pi) evenly (16 bins of 4,096 pixels: 256 +- 5 sigma).
  std::vector<int> bins(16, 0);
  for (std::uint64_t p = 0; p < 4096; ++p) ++bins[std::size_t(pixel_rotation(1, p) / (2.0 * std::numbers::pi) * 16.0)];
  for (int b : bins) EXPECT_NEAR(b, 256, 80);
}

TEST(HemisphereSamples, SameArgumentsSameBitsOnEveryMachine) {
  // Golden values (this machine's, AMD EPYC, glibc 2.36): a machine whose library rounds cos/sin
  // otherwise, or a change to the sequence, the warp, the hash or the frame, fails here.
  EXPECT_EQ(pixel_hash(1, 0), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(pixel_hash(1, 12345), 0x346EDCE5F713F8EDull);
  const glm::vec3 d = sampled_direction(glm::normalize(glm::vec3(0.2f, 1.f, -0.4f)), 5, 12345, SampleSpec{});
  EXPECT_EQ(d, glm::vec3(-0x1.a77984p-2f, 0x1.76f6aep-1f, -0x1.14f8e4p-1f));
}

}  // namespace
}  // namespace oqbench
