// Fresnel reflectance, Snell's law and the mirror direction.
#include "renderer/shading/fresnel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace oqbench {
namespace {

constexpr double kPi = std::numbers::pi;

// Unit direction at angle `theta` from -N (N = +z), in the xz plane.
glm::vec3 incident_at(double theta) { return glm::vec3(float(std::sin(theta)), 0.f, float(-std::cos(theta))); }

// Transmittance from the transmission amplitudes (independent of the reflectance formulas):
//   Ts = (n2 cos t)/(n1 cos i) (2 n1 cos i / (n1 cos i + n2 cos t))^2, Tp likewise, T = (Ts+Tp)/2.
double transmittance(double cos_i, double n1, double n2) {
  const double sin_t = n1 / n2 * std::sqrt(1.0 - cos_i * cos_i);
  if (sin_t >= 1.0) return 0.0;
  const double cos_t = std::sqrt(1.0 - sin_t * sin_t);
  const double ts = 2.0 * n1 * cos_i / (n1 * cos_i + n2 * cos_t);
  const double tp = 2.0 * n1 * cos_i / (n2 * cos_i + n1 * cos_t);
  const double k = (n2 * cos_t) / (n1 * cos_i);
  return 0.5 * k * (ts * ts + tp * tp);
}

TEST(Fresnel, ReflectanceAndTransmittanceSumToOne) {
  for (double n1 : {1.0, 1.33, 1.5, 2.5})
    for (double n2 : {1.0, 1.2, 1.5, 2.5}) {
      const auto crit = critical_angle(n1, n2);
      for (int k = 0; k < 90; ++k) {
        const double theta = k * (kPi / 180.0);
        if (crit && std::abs(theta - *crit) < 1e-3) continue;  // the formulas are singular there
        const float r = fresnel_dielectric(float(std::cos(theta)), float(n1), float(n2));
        EXPECT_GE(r, 0.f);
        EXPECT_LE(r, 1.f);
        EXPECT_NEAR(double(r) + transmittance(std::cos(theta), n1, n2), 1.0, 2e-5)
            << "n1 " << n1 << " n2 " << n2 << " angle " << k;
      }
    }
}

TEST(Fresnel, NormalIncidence) {
  for (double n1 : {1.0, 1.33, 2.5})
    for (double n2 : {1.0, 1.5, 2.0}) {
      const double expected = std::pow((n1 - n2) / (n1 + n2), 2.0);
      EXPECT_NEAR(fresnel_dielectric(1.f, float(n1), float(n2)), expected, 1e-6);
    }
  EXPECT_NEAR(fresnel_dielectric(1.f, 1.f, 1.5f), 0.04f, 1e-6);
}

TEST(Fresnel, ReciprocalAndGrazing) {
  // The same interface crossed the other way (angle t instead of i) reflects the same.
  for (int k = 1; k < 89; ++k) {
    const double ti = k * (kPi / 180.0);
    const double tt = std::asin(std::sin(ti) / 1.5);
    EXPECT_NEAR(fresnel_dielectric(float(std::cos(ti)), 1.f, 1.5f), fresnel_dielectric(float(std::cos(tt)), 1.5f, 1.f),
                2e-5);
  }
  EXPECT_NEAR(fresnel_dielectric(0.f, 1.f, 1.5f), 1.f, 1e-6);  // grazing: all reflected
  EXPECT_EQ(fresnel_dielectric(1.f, 1.5f, 1.5f), 0.f);         // index-matched: nothing
  EXPECT_NEAR(fresnel_dielectric(0.5f, 1.2f, 1.2f), 0.f, 1e-7);
}

TEST(Fresnel, TotalInternalReflectionExactlyBeyondTheCriticalAngle) {
  const glm::vec3 n(0.f, 0.f, 1.f);
  for (double n1 : {1.33, 1.5, 2.5}) {
    const double crit = *critical_angle(n1, 1.0);
    EXPECT_NEAR(crit, std::asin(1.0 / n1), 1e-15);
    for (double delta : {1e-3, 1e-4}) {
      const double below = crit - delta, above = crit + delta;
      EXPECT_TRUE(refract(incident_at(below), n, float(n1), 1.f).has_value()) << n1 << " " << delta;
      EXPECT_FALSE(refract(incident_at(above), n, float(n1), 1.f).has_value()) << n1 << " " << delta;
      EXPECT_LT(fresnel_dielectric(float(std::cos(below)), float(n1), 1.f), 1.f);
      EXPECT_EQ(fresnel_dielectric(float(std::cos(above)), float(n1), 1.f), 1.f);
    }
    for (int k = 0; k < 90; ++k) {  // and all the way to grazing
      const double theta = k * (kPi / 180.0);
      if (std::abs(theta - crit) < 1e-3) continue;
      EXPECT_EQ(refract(incident_at(theta), n, float(n1), 1.f).has_value(), theta < crit);
      if (theta > crit) {
        EXPECT_EQ(fresnel_dielectric(float(std::cos(theta)), float(n1), 1.f), 1.f);
      }
    }
  }
  EXPECT_FALSE(critical_angle(1.0, 1.5).has_value());  // entering a denser medium: never
  for (int k = 0; k < 90; ++k) EXPECT_TRUE(refract(incident_at(k * kPi / 180.0), n, 1.f, 1.5f).has_value());
}

TEST(Refract, SnellsLaw) {
  const glm::vec3 n(0.f, 0.f, 1.f);
  for (float n1 : {1.f, 1.5f})
    for (float n2 : {1.f, 1.33f, 2.5f})
      for (int k = 0; k < 90; k += 7) {
        const double theta = k * (kPi / 180.0);
        const auto t = refract(incident_at(theta), n, n1, n2);
        if (!t) {
          ASSERT_GT(n1 / n2 * std::sin(theta), 1.0);
          continue;
        }
        EXPECT_NEAR(glm::length(*t), 1.f, 1e-6f);
        EXPECT_LT(t->z, 0.f);  // crosses to the far side
        EXPECT_GE(t->x, 0.f);  // in the plane of incidence, same tangential direction
        EXPECT_NEAR(t->y, 0.f, 1e-7f);
        EXPECT_NEAR(n1 * std::sin(theta), n2 * std::sqrt(double(t->x) * t->x), 1e-5);
        // The normal may be given on either side.
        const auto t2 = refract(incident_at(theta), -n, n1, n2);
        ASSERT_TRUE(t2.has_value());
        EXPECT_NEAR(glm::length(*t - *t2), 0.f, 1e-6f);
      }
}

TEST(Refract, IndexOneLeavesRaysUnbent) {
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.2f, 1.f));
  for (int k = 0; k < 20; ++k) {
    const glm::vec3 i = glm::normalize(glm::vec3(std::sin(0.3f * k), 0.5f, -1.f - 0.1f * k));
    for (float ior : {1.f, 1.5f}) {
      const auto t = refract(i, n, ior, ior);
      ASSERT_TRUE(t.has_value());
      EXPECT_EQ(*t, i);
    }
  }
}

TEST(Reflect, MirrorsAboutTheNormal) {
  const glm::vec3 n(0.f, 0.f, 1.f);
  for (int k = 0; k < 90; k += 5) {
    const glm::vec3 i = incident_at(k * (kPi / 180.0));
    const glm::vec3 r = reflect(i, n);
    EXPECT_NEAR(r.x, i.x, 1e-7f);
    EXPECT_NEAR(r.z, -i.z, 1e-7f);
    EXPECT_EQ(reflect(i, -n), r);
    EXPECT_NEAR(glm::length(reflect(r, n) - i), 0.f, 1e-6f);
  }
}

}  // namespace
}  // namespace oqbench
