// Reflection, refraction and Fresnel (shaders/optics.h, the code the shaders run) on hard cases:
// normal and grazing incidence, just below / at / above the critical angle, eta = 1, eta < 1 and
// > 1, extreme eta; and Schlick's error against the exact formula, measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "optics.h"

using namespace prism::gpu;

namespace {
// Incident direction at angle theta (radians) from the normal +Z, travelling towards the surface.
vec3 incident(double theta) { return vec3(float(std::sin(theta)), 0.0f, float(-std::cos(theta))); }
const vec3 kN(0, 0, 1);
}  // namespace

// The lecture: docs/CONVENTIONS.md, *Sources*.
TEST(Optics, ReflectIsTheLecturesFormula) {
  vec3 I = normalize(vec3(0.3f, -0.2f, -1.0f));
  vec3 V = -I;
  vec3 lecture = 2.0f * dot(kN, V) * kN - V;
  EXPECT_LT(length(reflectDir(I, kN) - lecture), 1e-6f);
  EXPECT_LT(length(reflectDir(I, kN) - glm::reflect(I, kN)), 1e-6f);
}

TEST(Optics, RefractObeysSnellAndMatchesGlsl) {
  for (float eta : {1.0f / 1.33f, 1.0f / 1.52f, 1.0f / 2.42f, 1.33f, 1.52f, 2.42f, 0.4f, 1.0f})
    for (double deg = 0.0; deg < 89.9; deg += 2.5) {
      vec3 I = incident(deg * M_PI / 180.0);
      vec3 T = refractDir(I, kN, eta);
      EXPECT_LT(length(T - glm::refract(I, kN, eta)), 1e-6f);
      if (totalInternalReflection(float(std::cos(deg * M_PI / 180.0)), eta)) {
        EXPECT_EQ(T, vec3(0.0f)) << "TIR gives the zero vector";
        continue;
      }
      EXPECT_NEAR(length(T), 1.0f, 1e-5f);
      // n_i sin(theta_i) = n_t sin(theta_t): sin_t = eta sin_i.
      EXPECT_NEAR(std::sqrt(T.x * T.x + T.y * T.y), eta * std::sin(deg * M_PI / 180.0), 1e-5) << eta << " " << deg;
      EXPECT_LE(T.z, 0.0f) << "the refracted ray continues through the surface";
    }
  vec3 I = incident(0.7);
  EXPECT_LT(length(refractDir(I, kN, 1.0f) - I), 1e-6f) << "eta = 1 does not bend";
}

TEST(Optics, CriticalAngleIsSharp) {
  for (float n : {1.33f, 1.52f, 1.77f, 2.42f}) {
    float eta = n;  // leaving the medium into air
    double critical = std::asin(1.0 / n);
    EXPECT_FALSE(totalInternalReflection(float(std::cos(critical - 1e-4)), eta)) << n;
    EXPECT_TRUE(totalInternalReflection(float(std::cos(critical + 1e-4)), eta)) << n;
    EXPECT_LT(fresnelDielectric(float(std::cos(critical - 1e-3)), eta), 1.0f);
    EXPECT_EQ(fresnelDielectric(float(std::cos(critical + 1e-4)), eta), 1.0f);
    EXPECT_EQ(fresnelSchlickDielectric(float(std::cos(critical + 1e-4)), eta), 1.0f);
    // Just below the critical angle the reflectance rises steeply towards 1.
    EXPECT_GT(fresnelDielectric(float(std::cos(critical - 1e-4)), eta), 0.8f) << n;
  }
}

TEST(Optics, ExactFresnelAtNormalAndGrazingIncidence) {
  for (float n : {1.0f, 1.33f, 1.52f, 1.77f, 2.42f, 4.0f}) {
    float f0 = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
    EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / n), f0, 1e-6f) << "entering, n = " << n;
    EXPECT_NEAR(fresnelDielectric(1.0f, n), f0, 1e-6f) << "leaving, n = " << n;
    if (n != 1.0f) {
      EXPECT_NEAR(fresnelDielectric(0.0f, 1.0f / n), 1.0f, 1e-6f) << "grazing, n = " << n;
    }
  }
  EXPECT_EQ(fresnelDielectric(0.5f, 1.0f), 0.0f);                  // no interface
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-6f);  // glass
  // Brewster's angle: the p reflectance vanishes, R = rs^2 / 2. For n = 1.5: tan(theta_B) = 1.5.
  double thetaB = std::atan(1.5);
  double cosI = std::cos(thetaB), cosT = std::sqrt(1.0 - std::pow(std::sin(thetaB) / 1.5, 2));
  double rs = (cosI / 1.5 - cosT) / (cosI / 1.5 + cosT);
  EXPECT_NEAR(fresnelDielectric(float(cosI), 1.0f / 1.5f), 0.5 * rs * rs, 1e-6);
  // Out-of-range cosines are clamped, never NaN.
  EXPECT_TRUE(std::isfinite(fresnelDielectric(-0.2f, 1.0f / 1.5f)));
  EXPECT_TRUE(std::isfinite(fresnelDielectric(1.5f, 2.42f)));
}

TEST(Optics, SchlickErrorAgainstExactIsMeasured) {
  // The fast option's largest error over incidence angles (reflectance, absolute), entering each
  // lecture material from air and leaving it, printed and bounded at 1.2x this machine's
  // measurement (water 0.060, glass 0.035, sapphire 0.034, diamond 0.076: largest near grazing).
  // Leaving uses the transmitted angle, and exact Fresnel is symmetric under (theta_i, eta) ->
  // (theta_t, 1/eta), so both directions have the same error.
  struct { const char* name; float n; float bound; } materials[] = {
      {"water", 1.33f, 0.072f}, {"glass", 1.52f, 0.042f}, {"sapphire", 1.77f, 0.041f}, {"diamond", 2.42f, 0.091f}};
  for (const auto& m : materials) {
    double worstIn = 0.0, worstOut = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      float c = k / 1000.0f;
      worstIn = std::max(worstIn, double(std::abs(fresnelSchlickDielectric(c, 1.0f / m.n) - fresnelDielectric(c, 1.0f / m.n))));
      worstOut = std::max(worstOut, double(std::abs(fresnelSchlickDielectric(c, m.n) - fresnelDielectric(c, m.n))));
    }
    std::printf("  %-9s n = %.2f: Schlick's largest error %.4f entering, %.4f leaving\n", m.name, m.n, worstIn, worstOut);
    EXPECT_LT(worstIn, m.bound) << m.name;
    EXPECT_LT(worstOut, m.bound) << m.name;
  }
}
