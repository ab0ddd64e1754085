// The CPU reference integrators (engine/reference): the ground truth for the GPU prefilter, so each
// test checks against an analytic value, never against another part of the reference. Tolerances
// are stated where they are used; "rounding" ones are a few thousand ulps of double, the others bound
// the quadrature error of point-sampling texel centres (O(1/N²)): measured, then given a margin >= 3x.
// Runtime: ~0.15 s for the whole suite (cubes of 2..32 per face).
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "cube_map.h"
#include "io/image_io.h"
#include "reference/prefilter_reference.h"
#include "vk/check.h"

using namespace prism;
using namespace prism::reference;

namespace {

constexpr double kPi = 3.14159265358979323846;
using Field = std::function<glm::dvec3(glm::dvec3)>;

// A cube filled directly (not through makeCube, which lives in another file): radiance fn(dir) at
// every texel centre, stored as float like any CubeImage, alpha 1.
CubeImage cubeOf(uint32_t n, const Field& fn) {
  CubeImage cube;
  cube.size = n;
  for (uint32_t f = 0; f < 6; ++f) {
    ImageData& face = cube.faces[f];
    face.width = face.height = n;
    face.channels = 4;
    face.pixels.assign(size_t(n) * n * 4, 1.0f);
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        glm::dvec3 d = glm::normalize(glm::dvec3(gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / float(n))));
        glm::dvec3 v = fn(d);
        for (int c = 0; c < 3; ++c) face.at(i, j, c) = float(v[c]);
      }
  }
  return cube;
}

// The same in double: the cube's texel geometry with radiance fn(dir) evaluated at the reference's
// own (double) texel directions, so analytic checks are not limited by float storage.
Environment envOf(uint32_t n, const Field& fn) {
  Environment env = fromCube(cubeOf(n, [](glm::dvec3) { return glm::dvec3(0.0); }));
  for (EnvTexel& t : env.texels) t.radiance = fn(t.dir);
  return env;
}

ImageData latLongImage(uint32_t w, uint32_t h, const Field& fn) {
  ImageData img;
  img.width = w;
  img.height = h;
  img.channels = 4;
  img.pixels.assign(size_t(w) * h * 4, 1.0f);
  for (uint32_t j = 0; j < h; ++j)
    for (uint32_t i = 0; i < w; ++i) {
      glm::dvec3 d(gpu::latLongDirection((glm::vec2(i, j) + 0.5f) / glm::vec2(w, h)));
      glm::dvec3 v = fn(glm::normalize(d));
      for (int c = 0; c < 3; ++c) img.at(i, j, c) = float(v[c]);
    }
  return img;
}

long double solidAngleSum(const Environment& env) {
  long double s = 0;  // long double: the sum of 10⁵ terms, not the terms, would otherwise cost 1e-12
  for (const EnvTexel& t : env.texels) s += t.solidAngle;
  return s;
}

std::vector<glm::dvec3> testDirections(int count, unsigned seed) {
  std::vector<glm::dvec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
                                  {1, 1, 1}, {-1, 1, -1}, {1, -1, 0}, {0.3, 0.8, -0.5}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  for (int k = 0; k < count; ++k) dirs.push_back(glm::normalize(glm::dvec3(g(rng), g(rng), g(rng))));
  for (glm::dvec3& d : dirs) d = glm::normalize(d);
  return dirs;
}

double relErr(glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) / glm::length(b); }

// GGX D(h)·(n·l) for N = V = R, with the constants (they cancel in ratios anyway).
double ggxLobe(glm::dvec3 n, glm::dvec3 l, double roughness) {
  double a2 = std::pow(roughness, 4.0);
  glm::dvec3 h = glm::normalize(l + n);
  double nh = glm::dot(n, h);
  double d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d) * std::max(glm::dot(n, l), 0.0);
}

const glm::dvec3 kAxis = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));

}  // namespace

// ---- geometry -----------------------------------------------------------------------------------

TEST(ReferenceSolidAngle, CubeSumsTo4Pi) {
  for (uint32_t n : {1u, 2u, 7u, 16u, 128u}) {
    Environment env = fromCube(cubeOf(n, [](glm::dvec3) { return glm::dvec3(1.0); }));
    ASSERT_EQ(env.texels.size(), size_t(6) * n * n);
    // The per-face sum telescopes to 4·atan2(1, √3) = 2π/3 exactly; 1e-12 leaves rounding of the
    // 10⁵ per-texel differences (measured ~4e-15 at 512) and nothing else.
    EXPECT_NEAR(double(solidAngleSum(env)), 4.0 * kPi, 1e-12) << "n = " << n;
    for (const EnvTexel& t : env.texels) ASSERT_GT(t.solidAngle, 0.0);
  }
}

TEST(ReferenceSolidAngle, CubeTexelMatchesNumericIntegration) {
  // The sum test cannot tell the exact formula from any weights that add up to 4π (e.g. uniform
  // 4π/6N²), so integrate one corner and one centre texel numerically: Ω = ∫∫ dx dy / (1+x²+y²)^{3/2}
  // with a 400² midpoint rule, whose error (~h²·f''/24) is below 1e-7 relative; tolerance 1e-6.
  const uint32_t n = 4;
  Environment env = fromCube(cubeOf(n, [](glm::dvec3) { return glm::dvec3(0.0); }));
  for (uint32_t i : {0u, 1u}) {
    double x0 = 2.0 * i / n - 1.0, x1 = 2.0 * (i + 1) / n - 1.0;  // texel (i, i): corner and inner
    const int m = 400;
    double sum = 0.0, h = (x1 - x0) / m;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        double x = x0 + (a + 0.5) * h, y = x0 + (b + 0.5) * h;
        sum += h * h / std::pow(1.0 + x * x + y * y, 1.5);
      }
    for (uint32_t f = 0; f < 6; ++f)
      EXPECT_NEAR(env.texels[(size_t(f) * n + i) * n + i].solidAngle / sum, 1.0, 1e-6) << "face " << f << " i " << i;
  }
  EXPECT_LT(env.texels[0].solidAngle, 0.5 * env.texels[size_t(1) * n + 1].solidAngle);  // corners are small
}

TEST(ReferenceSolidAngle, LatLongSumsTo4Pi) {
  for (auto [w, h] : {std::pair{1u, 1u}, {16u, 8u}, {33u, 17u}, {512u, 256u}}) {
    Environment env = fromLatLong(latLongImage(w, h, [](glm::dvec3) { return glm::dvec3(1.0); }));
    ASSERT_EQ(env.texels.size(), size_t(w) * h);
    EXPECT_NEAR(double(solidAngleSum(env)), 4.0 * kPi, 1e-12) << w << "x" << h;  // telescopes, as the cube
    // Row 0 touches the pole: Ω = (2π/W)(1 − cos(π/H)).
    EXPECT_NEAR(env.texels[0].solidAngle / (2.0 * kPi / w * (1.0 - std::cos(kPi / h))), 1.0, 1e-13);
  }
  ImageData file = readImage(PRISM_TEST_DATA "/tiny_latlong.exr");
  Environment env = fromLatLong(file);
  EXPECT_EQ(env.texels.size(), size_t(file.width) * file.height);
  EXPECT_NEAR(double(solidAngleSum(env)), 4.0 * kPi, 1e-12);
}

TEST(ReferenceDirections, CubeTexelsFollowTheSharedCubeMap) {
  // The reference's double table must be shaders/cube_map.h's: the centre of texel (f, i, j) selects
  // face f and lands in texel (i, j) under the shared float code; 1e-6 is float precision.
  const uint32_t n = 8;
  Environment env = fromCube(cubeOf(n, [](glm::dvec3) { return glm::dvec3(0.0); }));
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        const EnvTexel& t = env.texels[(size_t(f) * n + j) * n + i];
        EXPECT_NEAR(glm::length(t.dir), 1.0, 1e-15);
        glm::vec3 d(t.dir);
        ASSERT_EQ(gpu::cubeFace(d), f);
        glm::vec2 st = gpu::cubeFaceST(d, f) * float(n);
        EXPECT_EQ(uint32_t(st.x), i);
        EXPECT_EQ(uint32_t(st.y), j);
        glm::dvec3 shared = glm::normalize(glm::dvec3(gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / float(n))));
        EXPECT_LT(glm::length(t.dir - shared), 1e-6);
      }
}

TEST(ReferenceDirections, LatLongPixelsFollowTheSharedMapping) {
  const uint32_t w = 12, h = 6;
  Environment env = fromLatLong(latLongImage(w, h, [](glm::dvec3) { return glm::dvec3(0.0); }));
  for (uint32_t j = 0; j < h; ++j)
    for (uint32_t i = 0; i < w; ++i) {
      const EnvTexel& t = env.texels[size_t(j) * w + i];
      glm::vec2 uv = (glm::vec2(i, j) + 0.5f) / glm::vec2(w, h);
      EXPECT_LT(glm::length(t.dir - glm::dvec3(gpu::latLongDirection(uv))), 1e-6);
      EXPECT_LT(glm::length(glm::vec2(gpu::latLongUV(glm::vec3(t.dir))) - uv), 1e-6);
    }
  EXPECT_GT(env.texels[0].dir.y, 0.9);  // the top row is +Y (docs/CONVENTIONS.md)
}

// ---- a constant environment is a fixed point ---------------------------------------------------

TEST(ReferenceConstant, PrefilterIrradianceAndSHKeepAConstant) {
  const glm::dvec3 L(0.25, 1.75, 42.0);  // exact in float
  Environment env = fromCube(cubeOf(8, [&](glm::dvec3) { return L; }));
  SH9 eSH = irradianceSH9(projectRadianceSH9(env));
  for (glm::dvec3 r : testDirections(40, 1)) {
    // Both prefilterGGX and irradiance are normalized weighted means, so a constant comes back to
    // rounding: 1e-12 relative.
    for (double roughness : {0.0, 1e-3, 0.25, 1.0})
      EXPECT_LT(relErr(prefilterGGX(env, r, roughness), L), 1e-12) << "roughness " << roughness;
    EXPECT_LT(relErr(irradiance(env, r), kPi * L), 1e-12);
    // SH: bands 1 and 2 of a constant vanish exactly on the cube's texel set (its symmetries give
    // Σ x_i·Ω = 0, Σ x_i x_j·Ω = δ_ij·4π/3), and the constants are exact, so E = π·L to rounding; 1e-9.
    EXPECT_LT(relErr(evalSH9(eSH, r), kPi * L), 1e-9);
  }
}

// ---- the GGX lobe -------------------------------------------------------------------------------

TEST(ReferenceGGX, SingleBrightTexelTracesTheLobe) {
  // One bright texel at l: prefilterGGX(R) = L·D(h)(n·l)·Ω / W(R), and W(R) = Σ D (n·l) Ω is the same
  // for every R in the continuum, so the ratio at two angles is the analytic D(h)(n·l) ratio. On a
  // 32² source W varies by quadrature error only: measured ≤ 3.9e-4 (rough 0.5, 1); tolerance 2e-3.
  // That catches α = roughness instead of roughness² (ratio off by orders of magnitude) and a missing
  // n·l (off by cos 10°/cos 25° − 1 = 8.7% at roughness 1, where D is flat).
  const uint32_t n = 32;
  CubeImage cube = cubeOf(n, [](glm::dvec3) { return glm::dvec3(0.0); });
  const uint32_t bi = 13, bj = 18;  // off the face centre, on +Z
  for (int c = 0; c < 3; ++c) cube.faces[4].at(bi, bj, c) = 1000.0f;
  Environment env = fromCube(cube);
  const glm::dvec3 l = env.texels[(size_t(4) * n + bj) * n + bi].dir;
  const glm::dvec3 axis = glm::normalize(glm::cross(l, glm::dvec3(1.0, 0.3, 0.0)));
  auto at = [&](double degrees) {
    double a = degrees * kPi / 180.0;
    return std::cos(a) * l + std::sin(a) * axis;
  };
  for (double roughness : {0.5, 1.0}) {
    for (auto [a1, a2] : {std::pair{10.0, 25.0}, {10.0, 40.0}, {0.0, 20.0}}) {
      double measured = prefilterGGX(env, at(a1), roughness).x / prefilterGGX(env, at(a2), roughness).x;
      double analytic = ggxLobe(at(a1), l, roughness) / ggxLobe(at(a2), l, roughness);
      EXPECT_NEAR(measured / analytic, 1.0, 2e-3) << "roughness " << roughness << " at " << a1 << "/" << a2;
    }
    // Past 90° the texel is below the lobe's horizon (n·l ≤ 0): exactly zero.
    EXPECT_EQ(prefilterGGX(env, at(95.0), roughness), glm::dvec3(0.0));
  }
}

// ---- energy ---------------------------------------------------------------------------------------

TEST(ReferenceEnergy, PrefilterKeepsTheMeanRadiance) {
  // A normalized kernel symmetric about R preserves the sphere's mean (∫∫ K(R·l) L(l) dl dR = ∫ L).
  const glm::dvec3 a = glm::normalize(glm::dvec3(0.2, -0.7, 0.4)), b = glm::normalize(glm::dvec3(0.9, 0.1, 0.3));
  Field linear = [&](glm::dvec3 d) { return glm::dvec3(1.0 + 0.5 * glm::dot(d, a), 2.0, 0.5); };
  Field smooth = [&](glm::dvec3 d) {
    double t = glm::dot(d, b);
    double lit = std::max(0.0, glm::dot(d, kAxis));
    return glm::dvec3(1.0 + 0.5 * glm::dot(d, a) + 0.4 * t * t + 0.3 * lit * lit * lit);
  };
  Environment envLinear = fromCube(cubeOf(16, linear)), envSmooth = fromCube(cubeOf(16, smooth));
  const glm::dvec3 meanLinear = meanRadiance(envLinear), meanSmooth = meanRadiance(envSmooth);
  for (double roughness : {0.1, 0.25, 0.5, 1.0}) {
    // Linear: exact on the cube too (the texel set is symmetric under d → −d), so only the float
    // storage of the 8² output counts: 2^-24 relative per texel; tolerance 1e-7 (measured 3e-9).
    EXPECT_LT(relErr(meanRadiance(prefilterCube(envLinear, 8, roughness)), meanLinear), 1e-7) << roughness;
    // Smooth, not symmetric: the quadrature error of an 8² output grid against a 16² source;
    // measured ≤ 2.6e-5 (at roughness 0.1, shrinking as the lobe widens); tolerance 1.5e-4. A lobe
    // that is not normalized, or not symmetric about R, is off by far more.
    EXPECT_LT(relErr(meanRadiance(prefilterCube(envSmooth, 8, roughness)), meanSmooth), 1.5e-4) << roughness;
  }
}

TEST(ReferencePrefilterCube, MirrorLevelOfTheSameSizeIsACopy) {
  // Roughness 0 at the source's size returns each source texel (its own centre is the nearest).
  CubeImage src = cubeOf(8, [](glm::dvec3 d) { return glm::dvec3(1.0 + d.x, 2.0 + d.y * d.z, 0.5 + d.z); });
  CubeImage mirror = prefilterCube(fromCube(src), 8, 0.0);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < 8; ++j)
      for (uint32_t i = 0; i < 8; ++i)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(mirror.faces[f].at(i, j, c), src.faces[f].at(i, j, c));
  EXPECT_EQ(relativeRMSE(mirror, src), 0.0);
}

TEST(ReferencePrefilterCube, MirrorTiesGoToTheLowestIndex) {
  // +Z is equidistant from the four +Z texel centres of a 2² cube (documented: lowest index wins,
  // which is face 4, row 0, column 0).
  Environment env = envOf(2, [](glm::dvec3) { return glm::dvec3(0.0); });
  for (size_t k = 0; k < env.texels.size(); ++k) env.texels[k].radiance = glm::dvec3(double(k));
  EXPECT_EQ(nearestRadiance(env, {0, 0, 1}).x, double(4 * 2 * 2));
  EXPECT_EQ(prefilterGGX(env, {0, 0, 1}, 0.0).x, double(4 * 2 * 2));
}

TEST(ReferencePrefilterCube, ThreadCountDoesNotChangeTheResult) {
  Environment env = fromCube(cubeOf(8, [](glm::dvec3 d) { return glm::dvec3(1.0 + d.x, 2.0 + d.y * d.z, 0.5 + d.z); }));
  CubeImage one = prefilterCube(env, 4, 0.3, 1), two = prefilterCube(env, 4, 0.3, 2);
  CubeImage three = prefilterCube(env, 4, 0.3, 3);
  for (uint32_t f = 0; f < 6; ++f) {
    EXPECT_EQ(one.faces[f].pixels, two.faces[f].pixels);  // bit-identical
    EXPECT_EQ(one.faces[f].pixels, three.faces[f].pixels);
  }
  // And it is prefilterGGX at the texel centres.
  EXPECT_NEAR(one.faces[2].at(1, 2, 0),
              prefilterGGX(env, glm::dvec3(gpu::cubeDirection(2, (glm::vec2(1, 2) + 0.5f) / 4.0f)), 0.3).x, 1e-6);
}

// ---- irradiance and SH -------------------------------------------------------------------------

TEST(ReferenceIrradiance, LinearEnvironmentIsAnalytic) {
  // L = a + b·(d·z)  ⇒  E(n) = π·a + (2π/3)·b·(n·z), for any axis z (here one off the world axes, and
  // world +Y, prism's up).
  const double a = 1.0, b = 0.5;
  for (glm::dvec3 z : {kAxis, glm::dvec3(0, 1, 0)}) {
    Field field = [&](glm::dvec3 d) { return glm::dvec3(a + b * glm::dot(d, z)); };
    auto analytic = [&](glm::dvec3 n) { return glm::dvec3(kPi * a + 2.0 * kPi / 3.0 * b * glm::dot(n, z)); };
    Environment cube = envOf(16, field);
    SH9 eCube = irradianceSH9(projectRadianceSH9(cube));
    Environment latlong = fromLatLong(latLongImage(64, 32, field));
    SH9 eLatLong = irradianceSH9(projectRadianceSH9(latlong));
    for (glm::dvec3 n : testDirections(60, 2)) {
      // Brute force: quadrature error of a 16² cube (measured ≤ 6.4e-4, at n = ±z); tolerance 3e-3.
      EXPECT_LT(relErr(irradiance(cube, n), analytic(n)), 3e-3);
      // SH on the cube: exact (the linear moments are exact on the cube's symmetric texel set, band 2
      // of an odd function is zero), so rounding only; tolerance 1e-9.
      EXPECT_LT(relErr(evalSH9(eCube, n), analytic(n)), 1e-9);
      // Lat-long 64×32 (float storage, no cube symmetry): quadrature error, measured ≤ 3.1e-4 (brute
      // force) and 5.8e-4 (SH); tolerance 2e-3.
      EXPECT_LT(relErr(irradiance(latlong, n), analytic(n)), 2e-3);
      EXPECT_LT(relErr(evalSH9(eLatLong, n), analytic(n)), 2e-3);
    }
  }
}

TEST(ReferenceIrradiance, BandThreeIsInvisible) {
  // The clamped cosine has Â3 = 0: L = 1 + 0.2·P3(d·z)-shaped (5t³ − 3t) gives E = π everywhere.
  // This checks irradiance() itself (no SH involved); quadrature error measured 1.7e-4; tolerance 1e-3.
  Environment env = envOf(16, [](glm::dvec3 d) {
    double t = glm::dot(d, kAxis);
    return glm::dvec3(1.0 + 0.2 * (5.0 * t * t * t - 3.0 * t));
  });
  for (glm::dvec3 n : testDirections(60, 3)) EXPECT_NEAR(irradiance(env, n).x / kPi, 1.0, 1e-3);
}

TEST(ReferenceSH, IrradianceMatchesBruteForceOnABandTwoEnvironment) {
  // A random environment of band ≤ 2 (random coefficients c, a DC term keeping it positive): its
  // irradiance is exactly evalSH9(irradianceSH9(c)), so SH9 is exact in the continuum and both paths
  // only carry the quadrature error of a 16² cube: measured ≤ 3.4e-4 (brute force), 9.1e-5 (SH) and
  // 2.6e-4 (SH against brute force); tolerance 2e-3. A wrong Â2 or Y2m is off by several percent.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  SH9 c;
  for (glm::dvec3& v : c) v = glm::dvec3(u(rng), u(rng), u(rng));
  c[0] += glm::dvec3(3.0);
  Environment env = envOf(16, [&](glm::dvec3 d) { return evalSH9(c, d); });
  SH9 projected = projectRadianceSH9(env);
  for (int k = 0; k < 9; ++k) EXPECT_LT(glm::length(projected[k] - c[k]), 3e-3) << k;  // measured 6.6e-4
  SH9 eSH = irradianceSH9(projected), eExact = irradianceSH9(c);
  for (glm::dvec3 n : testDirections(60, 4)) {
    glm::dvec3 brute = irradiance(env, n), exact = evalSH9(eExact, n), sh = evalSH9(eSH, n);
    EXPECT_LT(relErr(brute, exact), 2e-3);
    EXPECT_LT(relErr(sh, exact), 2e-3);
    EXPECT_LT(relErr(sh, brute), 2e-3);
  }
}

TEST(ReferenceSH, AxisConventionIsPlainWorldXYZ) {
  // Documented: SH (x, y, z) are world (x, y, z), Y10 ∝ world z, Y1−1 ∝ world y.
  SH9 c{};
  c.fill(glm::dvec3(0.0));
  c[2] = glm::dvec3(1.0);  // Y10
  EXPECT_NEAR(evalSH9(c, {0, 0, 1}).x, std::sqrt(3.0 / (4.0 * kPi)), 1e-15);
  EXPECT_NEAR(evalSH9(c, {0, 1, 0}).x, 0.0, 1e-15);
  c[2] = glm::dvec3(0.0);
  c[1] = glm::dvec3(1.0);  // Y1−1
  EXPECT_NEAR(evalSH9(c, {0, 1, 0}).x, std::sqrt(3.0 / (4.0 * kPi)), 1e-15);
  // The constants are the exact ones R&H round to six digits.
  c.fill(glm::dvec3(1.0));
  glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.4, 0.8));
  double x = d.x, y = d.y, z = d.z;
  double expected = 0.282095 + 0.488603 * (x + y + z) + 1.092548 * (x * y + y * z + x * z) +
                    0.315392 * (3 * z * z - 1) + 0.546274 * (x * x - y * y);
  EXPECT_NEAR(evalSH9(c, d).x, expected, 1e-5);  // six-digit constants: ≤ 5e-7 each
}

// ---- robustness ---------------------------------------------------------------------------------

TEST(ReferenceNonFinite, TexelsAreCountedAndResultsStayFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  CubeImage cube = cubeOf(8, [](glm::dvec3 d) { return glm::dvec3(1.0 + 0.5 * d.x, 1.0, 2.0); });
  CubeImage clean = cube;
  cube.faces[0].at(3, 3, 0) = nan;
  cube.faces[2].at(1, 5, 1) = inf;
  cube.faces[5].at(7, 0, 2) = -inf;
  cube.faces[5].at(6, 0, 0) = nan;  // a texel with two bad channels counts once
  cube.faces[5].at(6, 0, 1) = inf;
  for (auto [f, i, j] : {std::tuple{0u, 3u, 3u}, {2u, 1u, 5u}, {5u, 7u, 0u}, {5u, 6u, 0u}})
    for (int c = 0; c < 3; ++c) clean.faces[f].at(i, j, c) = 0.0f;  // what the reference must see
  Environment env = fromCube(cube), expected = fromCube(clean);
  EXPECT_EQ(env.nonFinite, 4u);
  EXPECT_EQ(expected.nonFinite, 0u);
  for (size_t k = 0; k < env.texels.size(); ++k) ASSERT_EQ(env.texels[k].radiance, expected.texels[k].radiance);
  SH9 sh = projectRadianceSH9(env);
  for (glm::dvec3 r : testDirections(10, 5)) {
    for (double roughness : {0.0, 1e-4, 0.5, 1.0}) {
      glm::dvec3 v = prefilterGGX(env, r, roughness);
      EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
      EXPECT_EQ(v, prefilterGGX(expected, r, roughness));
    }
    glm::dvec3 e = irradiance(env, r), s = evalSH9(sh, r);
    EXPECT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.z));
    EXPECT_TRUE(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z));
  }
  ImageData ll = latLongImage(8, 4, [](glm::dvec3) { return glm::dvec3(1.0); });
  ll.at(2, 1, 1) = nan;
  EXPECT_EQ(fromLatLong(ll).nonFinite, 1u);
  // A non-finite texel in the cube under test makes the error infinite, never NaN.
  EXPECT_EQ(relativeRMSE(cube, clean), std::numeric_limits<double>::infinity());
}

TEST(ReferenceGGX, TinyRoughnessIsFiniteAndNearTheMirror) {
  // α = 1e-8 (roughness 1e-4): D peaks at ~1e15. At a texel centre the nearest texel outweighs its
  // neighbours by ~(α²/angle²)⁻² ≈ 1e26, so the mirror value comes back to rounding (1e-12).
  Environment env = envOf(16, [](glm::dvec3 d) { return glm::dvec3(1.0 + 0.5 * glm::dot(d, kAxis), 2.0, 3.0); });
  for (size_t k = 0; k < env.texels.size(); k += 7)
    ASSERT_LT(relErr(prefilterGGX(env, env.texels[k].dir, 1e-4), env.texels[k].radiance), 1e-12) << k;
  // Elsewhere the under-resolved lobe blends the few texels around R (documented). The field moves by
  // 0.5 × one texel spacing (≤ 0.125 rad at 16²) ≈ 0.06 against |L| ≈ 3.6, 1.7e-2 per spacing, and the
  // ~1/angle⁴ blend reaches about two spacings out: tolerance 3e-2 (measured 1.1e-2).
  for (glm::dvec3 r : testDirections(100, 6)) {
    glm::dvec3 v = prefilterGGX(env, r, 1e-4);
    ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    EXPECT_LT(relErr(v, nearestRadiance(env, r)), 3e-2);
  }
  // Far below that, the weights underflow (or α² does) and the documented fallback is the mirror.
  glm::dvec3 r = glm::normalize(glm::dvec3(0.3, 0.2, 0.9));
  EXPECT_EQ(prefilterGGX(env, r, 1e-60), nearestRadiance(env, r));
  EXPECT_EQ(prefilterGGX(env, r, 1e-100), nearestRadiance(env, r));
  glm::dvec3 v = prefilterGGX(env, r, 1e-30);
  EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
}

TEST(ReferenceGGX, RejectsBadArguments) {
  Environment env = envOf(2, [](glm::dvec3) { return glm::dvec3(1.0); });
  EXPECT_THROW(prefilterGGX(env, {0, 0, 0}, 0.5), Error);
  EXPECT_THROW(prefilterGGX(env, {0, 0, 1}, -0.1), Error);
  EXPECT_THROW(prefilterGGX(env, {0, 0, 1}, std::nan("")), Error);
  EXPECT_THROW(prefilterCube(env, 0, 0.5), Error);
}

// ---- levels and metrics -------------------------------------------------------------------------

TEST(ReferenceLevels, RoughnessPerLevel) {
  EXPECT_EQ(levelRoughness(0, 1), 0.0);
  EXPECT_EQ(levelRoughness(0, 6), 0.0);
  EXPECT_DOUBLE_EQ(levelRoughness(2, 6), 0.4);
  EXPECT_EQ(levelRoughness(5, 6), 1.0);
  EXPECT_EQ(levelRoughness(9, 6), 1.0);  // clamped
  EXPECT_EQ(roughnessLod(0.7, 1), 0.0);
  for (uint32_t l = 0; l < 8; ++l) EXPECT_DOUBLE_EQ(roughnessLod(levelRoughness(l, 8), 8), double(l));
}

TEST(ReferenceMetrics, RelativeRMSEAndMeanRadiance) {
  CubeImage ref = cubeOf(4, [](glm::dvec3 d) { return glm::dvec3(1.0 + 0.5 * d.x, 1.0, 2.0); });
  EXPECT_EQ(relativeRMSE(ref, ref), 0.0);
  CubeImage scaled = ref;
  for (ImageData& f : scaled.faces)
    for (size_t k = 0; k < f.pixels.size(); ++k)
      if (k % 4 != 3) f.pixels[k] *= 1.25f;  // alpha untouched, and ignored anyway
  EXPECT_NEAR(relativeRMSE(scaled, ref), 0.25, 1e-7);  // exact in float: 1.25·x is one rounding
  EXPECT_THROW(relativeRMSE(cubeOf(2, [](glm::dvec3) { return glm::dvec3(1.0); }), ref), Error);

  // Only +X lit: the mean is its solid-angle share, 1/6 by symmetry.
  CubeImage oneFace = cubeOf(4, [](glm::dvec3) { return glm::dvec3(0.0); });
  for (size_t k = 0; k < oneFace.faces[0].pixels.size(); ++k) oneFace.faces[0].pixels[k] = 1.0f;
  EXPECT_LT(relErr(meanRadiance(oneFace), glm::dvec3(1.0 / 6.0)), 1e-12);
  // Not a plain texel average: on a 4² face the corner texels are smaller (weighted ≠ unweighted).
  CubeImage corners = cubeOf(4, [](glm::dvec3) { return glm::dvec3(0.0); });
  for (ImageData& f : corners.faces)
    for (auto [i, j] : {std::pair{0u, 0u}, {3u, 0u}, {0u, 3u}, {3u, 3u}})
      for (int c = 0; c < 3; ++c) f.at(i, j, c) = 1.0f;
  EXPECT_LT(meanRadiance(corners).x, 4.0 / 16.0 * 0.8);
}

TEST(Reference, LobeWeightIntegralIsWhatFineCubeWeightsSumTo) {
  // ggxLobeWeightIntegral against the sum of prefilterGGX's weights over every texel of a 256 cube
  // (exact solid angles), around a direction off every axis: within 0.1 % for roughness 0.25 to 1,
  // 1 % at 0.1 (a lobe a few texels wide). At roughness 1 (alpha 1) the weight is 1 (n.l): pi.
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.5, 0.81));
  const uint32_t size = 256;
  for (double roughness : {0.1, 0.25, 0.5, 0.75, 1.0}) {
    const double a2 = std::pow(roughness, 4.0);
    double sum = 0.0;
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < size; ++j)
        for (uint32_t i = 0; i < size; ++i) {
          glm::dvec3 l = glm::normalize(glm::dvec3(gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / float(size))));
          double nl = glm::dot(n, l);
          if (nl <= 0.0) continue;
          glm::dvec3 c = glm::cross(n, l);
          double d = glm::dot(c, c) / (2.0 * (1.0 + nl)) + a2 * (1.0 + nl) * 0.5;
          sum += (a2 / d) * (a2 / d) * nl * gpu::cubeTexelSolidAngle(i, j, size);
        }
    const double w = reference::ggxLobeWeightIntegral(roughness);
    EXPECT_NEAR(sum / w, 1.0, roughness < 0.2 ? 1e-2 : 1e-3) << "roughness " << roughness << ": sum " << sum << ", W " << w;
  }
  EXPECT_NEAR(reference::ggxLobeWeightIntegral(1.0), 3.14159265358979, 1e-9);
}
