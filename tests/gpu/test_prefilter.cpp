// The GPU prefilter against the CPU double-precision reference (engine/reference), per level and
// per method, on real environments reduced to test size; energy, SH irradiance, seams, hard cases.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <tuple>

#include "cube_map.h"
#include "gpu/gpu_test.h"
#include "gpu/prefilter_test_util.h"
#include "io/environment_io.h"
#include "io/paths.h"
#include "passes/environment.h"
#include "frame/frame_plan.h"
#include "frame/renderer.h"
#include "passes/brdf_table.h"
#include "passes/bright_split_pass.h"
#include "passes/irradiance_pass.h"
#include "passes/prefilter_pass.h"
#include "reference/kernel_fit.h"
#include "reference/prefilter_reference.h"
#include "vk/transfer.h"

using prism::test::GpuTest;
namespace ref = prism::reference;

namespace {

using Result = prism::test::PrefilterResult;
using prism::test::prefilter;
using prism::test::reducedEnvironment;

// Largest step between texels adjacent across any face edge, and between neighbours inside faces.
std::pair<double, double> seamAndInteriorSteps(const prism::CubeImage& c) {
  using namespace prism::gpu;
  const uint32_t n = c.size;
  double seam = 0.0, interior = 0.0;
  auto lum = [](glm::vec4 v) { return double(v.r + v.g + v.b); };
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        glm::vec4 here(c.faces[f].at(i, j, 0), c.faces[f].at(i, j, 1), c.faces[f].at(i, j, 2), 0);
        if (i + 1 < n) {
          glm::vec4 right(c.faces[f].at(i + 1, j, 0), c.faces[f].at(i + 1, j, 1), c.faces[f].at(i + 1, j, 2), 0);
          interior = std::max(interior, std::abs(lum(right) - lum(here)));
        }
        if (i == n - 1) {  // the texel across the right edge: step one texel further along s
          glm::vec3 d = cubeDirection(f, vec2((float(i) + 1.5f) / float(n), (float(j) + 0.5f) / float(n)));
          uint32_t g = cubeFace(d);
          vec2 st = cubeFaceST(d, g) * float(n);
          uint32_t x = std::min(n - 1, uint32_t(st.x)), y = std::min(n - 1, uint32_t(st.y));
          glm::vec4 across(c.faces[g].at(x, y, 0), c.faces[g].at(x, y, 1), c.faces[g].at(x, y, 2), 0);
          seam = std::max(seam, std::abs(lum(across) - lum(here)));
        }
      }
  return {seam, interior};
}

}  // namespace

TEST_F(GpuTest, ConstantEnvironmentStaysConstantInEveryLevel) {
  prism::CubeImage source = prism::makeCube(16);
  for (auto& face : source.faces)
    for (size_t i = 0; i < face.pixels.size(); i += 4) face.pixels[i] = 0.5f, face.pixels[i + 1] = 2.0f, face.pixels[i + 2] = 8.0f;
  for (auto method : {prism::PrefilterMethod::Importance, prism::PrefilterMethod::Kernel}) {
    Result r = prefilter(*ctx, *runner, source, 16, method, 32);
    for (const auto& level : r.levels.levels)
      for (const auto& face : level.faces)
        for (size_t i = 0; i < face.pixels.size(); i += 4) {
          // fp16 storage: 0.5, 2 and 8 are exact; the weighted mean of equal values may round by
          // one float ulp before the fp16 store, which the store absorbs.
          ASSERT_NEAR(face.pixels[i], 0.5f, 1e-3f);
          ASSERT_NEAR(face.pixels[i + 1], 2.0f, 2e-3f);
          ASSERT_NEAR(face.pixels[i + 2], 8.0f, 8e-3f);
        }
    // SH of a constant: only l = 0, E = pi L.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.sh.coeffs[0][c] * 0.282095f, float(M_PI) * source.faces[0].pixels[c], 2e-3f * 8);
  }
}

TEST_F(GpuTest, PrefilterMatchesTheReferencePerLevel) {
  // Both shipped environments at 32 per face (reduced from their cubes); output 16 per face, 5
  // levels (roughness 0, .25, .5, .75, 1). Tolerances: the worst relative RMSE and energy error
  // each setting shows over levels 1-4 on this machine, with about 1.5x margin; measured values are
  // printed. Energy: the level's mean radiance against the reference level's (the reference's own
  // mean differs from the source's by up to 4.5 % at these coarse levels: texel centres are a
  // coarse quadrature of the filtered sphere). Level 0 is the mirror level: fp16 only.
  struct Case {
    const char* env;
    prism::PrefilterMethod method;
    uint32_t samples;
    float growth;
    uint32_t bright;  // the bright split's texels (0: off)
    double tolerance, energyTolerance;
  };
  constexpr uint32_t kAuto = prism::kBrightAuto;
  const Case cases[] = {
      // The dynamic default (48 samples, x2 per level, bright texels auto: 128 here) and the bake
      // default (256, x4, 1024), each also without the split, and the fixed kernel.
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Importance, 48, 2.0f, kAuto, 0.009, 0.005},
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Importance, 256, 4.0f, 1024, 0.0012, 0.0008},
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Importance, 64, 2.0f, 0, 0.18, 0.04},
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Importance, 256, 4.0f, 0, 0.035, 0.017},
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Kernel, 0, 1.0f, 0, 0.33, 0.16},
      // Bake's default: the quadrature (no samples, no split; measured 0.14 / 0.10 %).
      {"studio_small_03_1k.hdr", prism::PrefilterMethod::Quadrature, 0, 1.0f, 0, 0.003, 0.002},
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Quadrature, 0, 1.0f, 0, 0.003, 0.002},
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Importance, 48, 2.0f, kAuto, 0.0045, 0.0015},
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Importance, 256, 4.0f, 1024, 0.002, 0.002},
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Importance, 64, 2.0f, 0, 0.33, 0.06},
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Importance, 256, 4.0f, 0, 0.10, 0.025},
      // (measured 0.77: the kernel does not generalize to a sun; below 1, where a black level would pass)
      {"rooitou_park_1k.hdr", prism::PrefilterMethod::Kernel, 0, 1.0f, 0, 0.9, 0.22},
  };
  std::string loaded;
  prism::CubeImage source;
  ref::Environment env;
  std::vector<prism::CubeImage> expected;
  for (const Case& c : cases) {
    if (loaded != c.env) {
      loaded = c.env;
      source = reducedEnvironment(c.env, 32);
      env = ref::fromCube(source);
      expected.clear();
      expected.push_back(prism::cubeMipChain(source).levels[1]);  // the mirror level of a 16 output from a 32 source
      for (uint32_t l = 1; l < 5; ++l) expected.push_back(ref::prefilterCube(env, 16 >> l, ref::levelRoughness(l, 5)));
    }
    Result r = prefilter(*ctx, *runner, source, 16, c.method, c.samples, c.growth, c.bright);
    ASSERT_EQ(r.levels.levels.size(), 5u);
    const std::string what = std::string(c.env) + " " + prism::methodName(c.method) + " " + std::to_string(c.samples) +
                             (c.bright == kAuto ? " split auto" : c.bright ? " split " + std::to_string(c.bright) : "");
    double worst = 0.0, worstEnergy = 0.0;
    for (uint32_t l = 0; l < 5; ++l) {
      double err = ref::relativeRMSE(r.levels.levels[l], expected[l]);
      glm::dvec3 mean = ref::meanRadiance(r.levels.levels[l]), refMean = ref::meanRadiance(expected[l]);
      double energy = (mean.r + mean.g + mean.b) / (refMean.r + refMean.g + refMean.b) - 1.0;
      EXPECT_LT(err, l == 0 ? 1e-3 : c.tolerance) << what << " level " << l;
      EXPECT_LT(std::abs(energy), l == 0 ? 1e-3 : c.energyTolerance) << what << " level " << l;
      if (l > 0) worst = std::max(worst, err), worstEnergy = std::max(worstEnergy, std::abs(energy));
    }
    std::printf("  %-44s x%.0f: worst relative RMSE %.4f, worst energy error %.4f\n", what.c_str(), c.growth, worst,
                worstEnergy);
  }
}

namespace {

// The split's candidate thresholds (shared.h): t_k = 4 mean 2^(k >> 2) (1 + (k & 3) / 4).
double splitCandidate(uint32_t k, double base) { return base * std::ldexp(1.0 + 0.25 * (k & 3u), int(k >> 2)); }

// The split's residual, level 0 read back: min(L, T) of every texel.
void expectResidualClampedAt(prism::Context& ctx, prism::CommandRunner& runner, const prism::BrightSplitPass& pass,
                             const prism::CubeImage& source, float T) {
  prism::CubeImage residual = prism::readbackCube(ctx, runner, pass.residual(), prism::BrightSplitPass::kResidualReadyState, 0);
  for (uint32_t f = 0; f < 6; ++f)
    for (size_t p = 0; p < residual.faces[f].pixels.size(); ++p)
      if (p % 4 != 3) {
        ASSERT_EQ(residual.faces[f].pixels[p], std::min(source.faces[f].pixels[p], T)) << "face " << f << " value " << p;
      }
}

void checkBrightSplit(prism::Context& ctx, prism::CommandRunner& runner, const char* envName, uint32_t size, uint32_t allowed) {
  // The split of `envName` at `size` per face into at most `allowed` texels: the threshold is the
  // smallest candidate that leaves at most `allowed` texels above it; the list is exactly those
  // texels, in texel order (face, row, column: the order across the split's workgroups), with
  // their directions, solid angles and max(L - T, 0); the residual is min(L, T) texel for texel;
  // two runs give the same bits.
  SCOPED_TRACE(std::string(envName) + " at " + std::to_string(size) + ", " + std::to_string(allowed) + " texels");
  prism::CubeImage source = reducedEnvironment(envName, size);
  prism::EnvironmentMap env = prism::uploadEnvironment(ctx, runner, source);
  prism::BrightSplitPass pass(ctx, allowed);
  auto split = [&] {
    VkCommandBuffer cmd = runner.begin();
    pass.record(cmd, env.cube);
    runner.submitAndWait();
    return pass.readHeader(runner);
  };
  const prism::gpu::BrightHeader h = split();
  const uint32_t count = h.info.x;
  const float T = h.params.x;
  std::printf("  split of %s at %u (%u groups): %u entries of %u above T = %.2f (mean %.3f, candidate %u)\n", envName, size,
              prism::BrightSplitPass::groups(size), count, allowed, T, h.params.y, h.info.z);
  ASSERT_GT(count, 0u);
  ASSERT_LE(count, allowed);
  EXPECT_EQ(h.info.w, 6u * size * size);
  // The largest channel of the mean radiance, from the box mips' 1 x 1 top level (as the GPU).
  const prism::CubeMips chain = prism::cubeMipChain(source);
  const prism::CubeImage& topLevel = chain.levels.back();
  glm::dvec3 meanRgb(0.0);
  for (uint32_t f = 0; f < 6; ++f)
    for (int c = 0; c < 3; ++c) meanRgb[c] += topLevel.faces[f].at(0, 0, c) / 6.0;
  const double mean = std::max({meanRgb.r, meanRgb.g, meanRgb.b});
  EXPECT_NEAR(h.params.y, mean, 1e-4 * mean);
  ASSERT_LT(h.info.z, uint32_t(PRISM_BRIGHT_LEVELS));
  EXPECT_NEAR(T, splitCandidate(h.info.z, 4.0 * h.params.y), 1e-6 * T);
  auto largest = [&](uint32_t f, uint32_t i, uint32_t j) {
    return std::max({source.faces[f].at(i, j, 0), source.faces[f].at(i, j, 1), source.faces[f].at(i, j, 2)});
  };
  // The smallest candidate: the one below it would leave more than `allowed`.
  if (h.info.z > 0) {
    const double lower = splitCandidate(h.info.z - 1, 4.0 * h.params.y);
    uint32_t aboveLower = 0;
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < size; ++j)
        for (uint32_t i = 0; i < size; ++i) aboveLower += largest(f, i, j) > lower ? 1u : 0u;
    EXPECT_GT(aboveLower, allowed) << "candidate " << h.info.z - 1 << " (" << lower << ") would have been allowed";
  }
  // The list: the texels above T in texel order.
  const std::vector<prism::gpu::GpuBright> entries = pass.readEntries(runner);
  ASSERT_EQ(entries.size(), count);
  uint32_t k = 0;
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < size; ++j)
      for (uint32_t i = 0; i < size; ++i) {
        if (!(largest(f, i, j) > T)) continue;
        ASSERT_LT(k, count) << "more texels above T than entries";
        const glm::vec3 d = glm::normalize(prism::gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / float(size)));
        const prism::gpu::GpuBright& e = entries[k++];
        EXPECT_LT(glm::length(glm::vec3(e.dirSolidAngle) - d), 1e-6f) << "entry " << k - 1 << ": face " << f << " texel " << i << "," << j;
        // (float atan on both sides, the device's to its own precision)
        EXPECT_NEAR(e.dirSolidAngle.w, prism::gpu::cubeTexelSolidAngle(i, j, size), 2e-4 * e.dirSolidAngle.w);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(e.radiance[c], std::max(source.faces[f].at(i, j, c) - T, 0.0f));
      }
  EXPECT_EQ(k, count) << "the list holds exactly the texels above the threshold";
  expectResidualClampedAt(ctx, runner, pass, source, T);
  // Deterministic: the same list (its order included) and threshold.
  const prism::gpu::BrightHeader again = split();
  EXPECT_EQ(again.info, h.info);
  EXPECT_EQ(again.params, h.params);
  std::vector<prism::gpu::GpuBright> second = pass.readEntries(runner);
  ASSERT_EQ(entries.size(), second.size());
  EXPECT_EQ(std::memcmp(entries.data(), second.data(), entries.size() * sizeof(entries[0])), 0);
}

}  // namespace

TEST_F(GpuTest, BrightSplitConservesTheSourceAndIsDeterministic) {
  // rooitou_park's 69 000 sun in 2 groups; the studio's soft boxes and Kerner's sky at 64 (6 groups),
  // whose lists fill many groups.
  checkBrightSplit(*ctx, *runner, "rooitou_park_1k.hdr", 32, 64);
  checkBrightSplit(*ctx, *runner, "studio_small_03_1k.hdr", 64, 256);
  checkBrightSplit(*ctx, *runner, "kerner_latlong_1k.exr", 64, 64);
}

TEST(BrightSplit, AutoTexelCountGrowsWithTheFaceArea) {
  // size^2 / 128, at least 128, at most the list's capacity.
  EXPECT_EQ(prism::autoBrightTexels(16), 128u);
  EXPECT_EQ(prism::autoBrightTexels(128), 128u);
  EXPECT_EQ(prism::autoBrightTexels(256), 512u);
  EXPECT_EQ(prism::autoBrightTexels(362), 1023u);
  EXPECT_EQ(prism::autoBrightTexels(512), uint32_t(PRISM_BRIGHT_CAPACITY));
  EXPECT_EQ(prism::autoBrightTexels(16384), uint32_t(PRISM_BRIGHT_CAPACITY));
  EXPECT_EQ(prism::brightTexelsFor(prism::kBrightAuto, 256), 512u);
  EXPECT_EQ(prism::brightTexelsFor(0, 256), 0u);
  EXPECT_EQ(prism::brightTexelsFor(64, 256), 64u);
}

TEST_F(GpuTest, BrightSplitOfAConstantEnvironmentIsEmpty) {
  prism::CubeImage source = prism::makeCube(16);
  for (auto& face : source.faces) std::fill(face.pixels.begin(), face.pixels.end(), 2.0f);
  prism::EnvironmentMap env = prism::uploadEnvironment(*ctx, *runner, source);
  prism::BrightSplitPass pass(*ctx, 64);
  VkCommandBuffer cmd = runner->begin();
  pass.record(cmd, env.cube);
  runner->submitAndWait();
  EXPECT_EQ(pass.readHeader(*runner).info.x, 0u) << "nothing is 4x brighter than the mean";
}

TEST_F(GpuTest, IrradianceShMatchesTheReference) {
  // The GPU projects the source's 32-per-face level (here the source itself) with exact texel solid
  // angles in fp32; the reference does the same sum in double. Tolerance 1e-3 of the largest
  // coefficient: fp32 accumulation over 6144 texels.
  prism::CubeImage source = reducedEnvironment("studio_small_03_1k.hdr", 32);
  Result r = prefilter(*ctx, *runner, source, 16, prism::PrefilterMethod::Importance, 16);
  ref::SH9 expected = ref::irradianceSH9(ref::projectRadianceSH9(ref::fromCube(source)));
  double largest = 0.0;
  for (const auto& c : expected) largest = std::max({largest, std::abs(c.r), std::abs(c.g), std::abs(c.b)});
  for (int k = 0; k < 9; ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.sh.coeffs[k][c], expected[k][c], 1e-3 * largest) << "coefficient " << k;
}

TEST_F(GpuTest, SunOf69000HasNoFireflyAndNoOverflow) {
  // rooitou_park: a sun of ~69 000 over a few texels. Every level is finite, within the fp16 range,
  // and no texel exceeds the reference's maximum for its level by more than 50 % (a firefly is a
  // lone texel many times too bright); the error stays bounded.
  prism::CubeImage source = reducedEnvironment("rooitou_park_1k.hdr", 32);
  ref::Environment env = ref::fromCube(source);
  Result r = prefilter(*ctx, *runner, source, 16, prism::PrefilterMethod::Importance, 64);
  for (uint32_t l = 1; l < r.levels.levels.size(); ++l) {
    prism::CubeImage expected = ref::prefilterCube(env, 16 >> l, ref::levelRoughness(l, 5));
    float refMax = 0.0f, gotMax = 0.0f;
    for (int f = 0; f < 6; ++f)
      for (size_t i = 0; i < expected.faces[f].pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        float v = r.levels.levels[l].faces[f].pixels[i];
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_LE(v, 65504.0f);
        refMax = std::max(refMax, expected.faces[f].pixels[i]);
        gotMax = std::max(gotMax, v);
      }
    double err = ref::relativeRMSE(r.levels.levels[l], expected);
    std::printf("  sun level %u: max %.1f (reference %.1f), relative RMSE %.4f\n", l, gotMax, refMax, err);
    EXPECT_LT(gotMax, 1.5f * refMax) << "level " << l;
    EXPECT_LT(err, 0.35) << "level " << l;
  }
}

TEST_F(GpuTest, SunOfAMillionIsClampedToHalfFloatNeverInfinite) {
  // One texel of 1e6 (beyond fp16's 65504) in a sky of 1: the RGBA16F levels hold no Inf and no
  // NaN; where the true value exceeds 65504 (the mirror level at the sun) it is clamped to 65504,
  // and the rough levels, whose true values fit, follow the reference (the sun's energy is spread,
  // not lost to the clamp).
  prism::CubeImage source = prism::makeCube(32);
  for (auto& face : source.faces)
    for (size_t i = 0; i < face.pixels.size(); ++i) face.pixels[i] = 1.0f;
  for (int c = 0; c < 3; ++c) source.faces[2].at(20, 11, c) = 1e6f;  // on +Y, off-centre
  ref::Environment env = ref::fromCube(source);
  Result r = prefilter(*ctx, *runner, source, 16, prism::PrefilterMethod::Importance, 256, 4.0f);
  float mirrorMax = 0.0f;
  for (uint32_t l = 0; l < r.levels.levels.size(); ++l) {
    prism::CubeImage expected = ref::prefilterCube(env, 16 >> l, ref::levelRoughness(l, 5));
    float refMax = 0.0f;
    for (int f = 0; f < 6; ++f)
      for (size_t i = 0; i < expected.faces[f].pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        const float v = r.levels.levels[l].faces[f].pixels[i];
        ASSERT_TRUE(std::isfinite(v)) << "level " << l;
        ASSERT_LE(v, 65504.0f) << "level " << l;
        if (l == 0) mirrorMax = std::max(mirrorMax, v);
        refMax = std::max(refMax, expected.faces[f].pixels[i]);
      }
    const double err = ref::relativeRMSE(r.levels.levels[l], expected);
    std::printf("  1e6 sun level %u: reference max %.1f, relative RMSE %.4f\n", l, refMax, err);
    if (l >= 1) {
      EXPECT_LT(err, 0.35) << "level " << l << " (its reference max is " << refMax << ")";
    }
  }
  EXPECT_EQ(mirrorMax, 65504.0f) << "the sun in the mirror level is clamped to the largest half";
}

TEST_F(GpuTest, LevelsAreContinuousAcrossFaceEdges) {
  // A smooth environment with a bright lobe aimed at a cube corner (where three faces meet): in
  // every level the step between texels on either side of a face edge is no larger than the largest
  // step between neighbouring texels inside a face (plus 2 % for the edge's own curvature).
  prism::CubeImage source = prism::makeCube(32);
  const glm::vec3 corner = glm::normalize(glm::vec3(1, 1, 1));
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < 32; ++j)
      for (uint32_t i = 0; i < 32; ++i) {
        glm::vec3 d = glm::normalize(prism::gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / 32.0f));
        float v = 1.0f + 0.5f * d.y + 20.0f * std::exp(8.0f * (glm::dot(d, corner) - 1.0f));
        for (int c = 0; c < 3; ++c) source.faces[f].at(i, j, c) = v;
        source.faces[f].at(i, j, 3) = 1.0f;
      }
  Result r = prefilter(*ctx, *runner, source, 32, prism::PrefilterMethod::Importance, 256, 4.0f);
  for (uint32_t l = 0; l + 1 < r.levels.levels.size(); ++l) {
    auto [seam, interior] = seamAndInteriorSteps(r.levels.levels[l]);
    EXPECT_LE(seam, 1.02 * interior + 1e-6) << "level " << l << ": seam step " << seam << ", interior step " << interior;
  }
}

TEST_F(GpuTest, BrdfLutMatchesQuadrature) {
  // The split-sum table (1024 importance samples per texel) against a deterministic quadrature of
  // the same integrals over the hemisphere (400 x 800 midpoint cells in (theta, phi)):
  //   scale = Int D Vis (1 - Fc) n.l dl,  bias = Int D Vis Fc n.l dl,  Fc = (1 - v.h)^5,
  // Vis the height-correlated Smith visibility. Tolerance 0.012 absolute (measured 0.007: the
  // importance estimate's noise); scale + bias <= 1 everywhere (energy). The quadrature cannot
  // resolve a lobe this narrow at grazing (roughness 0.13 at N.V 0.04), so that corner is skipped.
  // Rows hold roughness y / (n - 1), 0 and 1 included.
  prism::BrdfTable table(*ctx, *runner);
  prism::ImageData lut = prism::readbackImage(*ctx, *runner, table.image(), prism::BrdfTable::kReadyState);
  const uint32_t n = prism::BrdfTable::kSize;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      ASSERT_GE(lut.at(x, y, 0), 0.0f);
      ASSERT_GE(lut.at(x, y, 1), 0.0f);
      ASSERT_LE(lut.at(x, y, 0) + lut.at(x, y, 1), 1.0f + 1e-3f) << x << "," << y;
    }
  auto quadrature = [](double NdotV, double roughness) {
    double a = roughness * roughness, a2 = a * a;
    glm::dvec3 V(std::sqrt(1.0 - NdotV * NdotV), 0.0, NdotV);
    double scale = 0.0, bias = 0.0;
    const int nt = 400, np = 800;
    for (int i = 0; i < nt; ++i) {
      double theta = (i + 0.5) / nt * M_PI / 2, st = std::sin(theta), ct = std::cos(theta);
      for (int j = 0; j < np; ++j) {
        double phi = (j + 0.5) / np * 2 * M_PI;
        glm::dvec3 L(st * std::cos(phi), st * std::sin(phi), ct);
        glm::dvec3 H = glm::normalize(L + V);
        double NdotH = H.z, VdotH = glm::dot(V, H), NdotL = L.z;
        double d = NdotH * NdotH * (a2 - 1.0) + 1.0;
        double D = a2 / (M_PI * d * d);
        double gv = NdotL * std::sqrt(NdotV * NdotV * (1.0 - a2) + a2);
        double gl = NdotV * std::sqrt(NdotL * NdotL * (1.0 - a2) + a2);
        double vis = 0.5 / (gv + gl);
        double fc = std::pow(1.0 - VdotH, 5.0);
        double dw = st * (M_PI / 2 / nt) * (2 * M_PI / np);
        scale += D * vis * (1.0 - fc) * NdotL * dw;
        bias += D * vis * fc * NdotL * dw;
      }
    }
    return std::pair{scale, bias};
  };
  double worst = 0.0;
  for (uint32_t y : {8u, 24u, 40u, 63u})
    for (uint32_t x : {2u, 16u, 40u, 63u}) {
      if (x == 2u && y == 8u) continue;
      const double roughness = double(y) / (n - 1);  // rows on 0 and 1
      auto [scale, bias] = quadrature((x + 0.5) / n, roughness);
      worst = std::max({worst, std::abs(lut.at(x, y, 0) - scale), std::abs(lut.at(x, y, 1) - bias)});
      EXPECT_NEAR(lut.at(x, y, 0), scale, 0.012) << "N.V " << (x + 0.5) / n << " roughness " << roughness;
      EXPECT_NEAR(lut.at(x, y, 1), bias, 0.012) << "N.V " << (x + 0.5) / n << " roughness " << roughness;
    }
  std::printf("  BRDF table against quadrature: largest difference %.5f\n", worst);
  // The third channel: the row's average albedo 2 Int E(mu) mu dmu (its midpoint sum), the same in
  // every texel of the row; the mirror row (roughness 0) loses nothing: exactly 1.
  for (uint32_t y = 0; y < n; ++y) {
    double average = 0.0;
    for (uint32_t x = 0; x < n; ++x) average += 2.0 * (lut.at(x, y, 0) + lut.at(x, y, 1)) * (x + 0.5) / n / n;
    for (uint32_t x = 0; x < n; ++x) ASSERT_NEAR(lut.at(x, y, 2), average, 1e-5) << x << "," << y;
  }
  EXPECT_NEAR(lut.at(0, 0, 2), 1.0, 1e-5);
  EXPECT_LT(lut.at(0, n - 1, 2), 0.5) << "roughness 1 loses more than half (single scattering)";
}

TEST_F(GpuTest, MirrorLevelWrittenByTheSplitIsTheMirrorPass) {
  // When the source has the output's size the split writes the mirror level itself (the renderer
  // then runs no mirror pass): it must be what the mirror pass writes, bit for bit, the fp16 clamp
  // of a 69 000 sun included.
  prism::CubeImage source = reducedEnvironment("rooitou_park_1k.hdr", 32);
  prism::EnvironmentMap env = prism::uploadEnvironment(*ctx, *runner, source);
  auto level0 = [&](uint32_t bright) {
    prism::PrefilterPass pass(*ctx, *runner, {32, 0, prism::PrefilterMethod::Importance, 16, 2.0f, {}, {}});
    const prism::FilterPlan plan = prism::filterPlan(bright, pass, 32);
    EXPECT_EQ(plan.mirrorInSplit, bright > 0);
    std::optional<prism::BrightSplitPass> split;
    if (plan.split) split.emplace(*ctx, bright);
    VkCommandBuffer cmd = runner->begin();
    prism::recordFilter(cmd, plan, split ? &*split : nullptr, pass, env.cube, env.sampler);
    runner->submitAndWait();
    return prism::readbackCube(*ctx, *runner, pass.cube(), prism::PrefilterPass::kReadyState, 0);
  };
  const prism::CubeImage bySplit = level0(64), byPass = level0(0);
  for (uint32_t f = 0; f < 6; ++f)
    ASSERT_EQ(std::memcmp(bySplit.faces[f].pixels.data(), byPass.faces[f].pixels.data(), bySplit.faces[f].pixels.size() * 4), 0)
        << "face " << f;
}

TEST_F(GpuTest, FrameFiltersItsProbeByQuadratureWhenAsked) {
  // capture --method quadrature: the frame makes its probe's cells each update and filters every
  // level from them (no bright split), the SH from the same cells. The dynamic demo (a 69 000 sun
  // in the probe) at a 32-texel probe, every level computed: levels 2..5 against the CPU reference
  // over the probe's own radiance (level 0, what the frame rendered), within 1 %; the SH's DC term
  // within 1 % of the radiance's exact projection.
  prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  scene.probe.size = 32;
  prism::RenderSettings settings;
  settings.width = 32;
  settings.height = 18;
  settings.method = prism::PrefilterMethod::Quadrature;
  settings.everything = true;
  prism::Renderer renderer(*ctx, scene, settings);
  const prism::FrameTiming t = renderer.renderFrame(0.0, prism::TimingClock::Fenced);
  ASSERT_TRUE(std::any_of(t.passes.begin(), t.passes.end(), [](const prism::PassTiming& p) { return p.name == "cells"; }));
  ASSERT_FALSE(std::any_of(t.passes.begin(), t.passes.end(), [](const prism::PassTiming& p) { return p.name == "bright split"; }));
  const prism::CubeImage radiance = prism::readbackCube(*ctx, *runner, renderer.probe().cube(), prism::ProbePass::kReadyState, 0);
  const ref::Environment env = ref::fromCube(radiance);
  const prism::CubeMips got = renderer.prefilter().read(*runner);
  ASSERT_EQ(got.levels.size(), 6u);
  for (uint32_t l = 2; l < 6; ++l) {
    const double err = ref::relativeRMSE(got.levels[l], ref::prefilterCube(env, 32 >> l, ref::levelRoughness(l, 6)));
    EXPECT_LT(err, 0.01) << "level " << l;
    std::printf("  level %u: relative RMSE %.4f %%\n", l, 100.0 * err);
  }
  const prism::gpu::GpuSH sh = renderer.irradiance().read();
  const ref::SH9 want = ref::irradianceSH9(ref::projectRadianceSH9(env));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sh.coeffs[0][c], want[0][c], 0.01 * want[0][c]) << "channel " << c;
}

namespace {

// The split of `envName` at `size` per face into at most `allowed` blocks of `block` x `block`
// texels: a block is listed where any of its texels is above T, T the smallest candidate that
// leaves at most `allowed` such blocks; each entry holds its block's power above T (per channel:
// the sum of max(L - T, 0) times each texel's solid angle), the block's solid angle, the
// power-weighted centroid of its texels' directions (weights: the largest channel of each texel's
// power) and their spread about it; the entries come in scan order (face, block row, block column);
// the residual is min(L, T) texel for texel.
void checkBrightBlocks(prism::Context& ctx, prism::CommandRunner& runner, const std::string& envName, const prism::CubeImage& source,
                       uint32_t allowed, uint32_t block) {
  const uint32_t size = source.size;
  SCOPED_TRACE(envName + " at " + std::to_string(size) + ", " + std::to_string(allowed) + " blocks of " + std::to_string(block));
  prism::EnvironmentMap env = prism::uploadEnvironment(ctx, runner, source);
  prism::BrightSplitPass pass(ctx, allowed, block);
  VkCommandBuffer cmd = runner.begin();
  pass.record(cmd, env.cube);
  runner.submitAndWait();
  ASSERT_EQ(pass.output().block, block);
  const prism::gpu::BrightHeader h = pass.readHeader(runner);
  const uint32_t count = h.info.x;
  const float T = h.params.x;
  std::printf("  split of %s at %u in blocks of %u: %u entries of %u above T = %.2f\n", envName.c_str(), size, block, count, allowed, T);
  ASSERT_GT(count, 0u);
  ASSERT_LE(count, allowed);
  ASSERT_LT(h.info.z, uint32_t(PRISM_BRIGHT_LEVELS));
  auto largest = [&](uint32_t f, uint32_t i, uint32_t j) {
    return std::max({source.faces[f].at(i, j, 0), source.faces[f].at(i, j, 1), source.faces[f].at(i, j, 2)});
  };
  auto brightest = [&](uint32_t f, uint32_t bx, uint32_t by) {
    float m = 0.0f;
    for (uint32_t y = 0; y < block; ++y)
      for (uint32_t x = 0; x < block; ++x) m = std::max(m, largest(f, bx * block + x, by * block + y));
    return m;
  };
  const uint32_t perRow = size / block;
  if (h.info.z > 0) {  // the candidate below T would have listed more than `allowed` blocks
    const double lower = splitCandidate(h.info.z - 1, 4.0 * h.params.y);
    uint32_t aboveLower = 0;
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t by = 0; by < perRow; ++by)
        for (uint32_t bx = 0; bx < perRow; ++bx) aboveLower += brightest(f, bx, by) > lower ? 1u : 0u;
    EXPECT_GT(aboveLower, allowed);
  }
  const std::vector<prism::gpu::GpuBright> entries = pass.readEntries(runner);
  ASSERT_EQ(entries.size(), count);
  uint32_t k = 0;
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t by = 0; by < perRow; ++by)
      for (uint32_t bx = 0; bx < perRow; ++bx) {
        if (!(brightest(f, bx, by) > T)) continue;
        ASSERT_LT(k, count) << "more blocks above T than entries";
        const prism::gpu::GpuBright& e = entries[k++];
        glm::dvec3 power(0.0), centre(0.0);
        double omega = 0.0, weight = 0.0;
        std::vector<std::pair<glm::dvec3, double>> points;
        for (uint32_t y = 0; y < block; ++y)
          for (uint32_t x = 0; x < block; ++x) {
            const uint32_t i = bx * block + x, j = by * block + y;
            const double w = prism::gpu::cubeTexelSolidAngle(i, j, size);
            glm::dvec3 excess;
            for (int c = 0; c < 3; ++c) excess[c] = std::max(double(source.faces[f].at(i, j, c)) - double(T), 0.0) * w;
            const glm::dvec3 d = glm::normalize(glm::dvec3(prism::gpu::cubeDirection(f, (glm::vec2(i, j) + 0.5f) / float(size))));
            const double m = std::max({excess.r, excess.g, excess.b});
            power += excess;
            omega += w;
            weight += m;
            centre += m * d;
            points.push_back({d, m});
          }
        centre = glm::normalize(centre);
        double spread = 0.0;
        for (const auto& [d, m] : points) spread += m * glm::dot(d - centre, d - centre);
        spread /= weight;
        const std::string where = "entry " + std::to_string(k - 1) + ": face " + std::to_string(f) + " block " + std::to_string(bx) +
                                  "," + std::to_string(by);
        // (The solid angles: differences of float atan on the device, as above, 2.4e-4 off at worst
        // in the corner blocks of a face of 34.)
        EXPECT_NEAR(e.dirSolidAngle.w, omega, 5e-4 * omega) << where;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(double(e.radiance[c]) * e.dirSolidAngle.w, power[c], 5e-4 * power[c] + 1e-12) << where;
        EXPECT_LT(glm::length(glm::dvec3(glm::vec3(e.dirSolidAngle)) - centre), 5e-6) << where;
        // (a texel is 1 / size across: the spread is of that order squared, where float leaves ~1e-7)
        EXPECT_NEAR(e.radiance.w, spread, 2e-3 * spread + 1e-9) << where;
      }
  EXPECT_EQ(k, count) << "the list holds exactly the blocks above the threshold";
  expectResidualClampedAt(ctx, runner, pass, source, T);
}

}  // namespace

TEST_F(GpuTest, BrightSplitInBlocksListsEachBlocksPowerAboveTheThreshold) {
  // The sun (a few blocks), the soft boxes and Kerner's sky (many, in many groups), blocks of 2 and 4.
  for (const auto& [name, allowed, block] : {std::tuple<const char*, uint32_t, uint32_t>{"rooitou_park_1k.hdr", 32, 2},
                                             {"studio_small_03_1k.hdr", 128, 2},
                                             {"kerner_latlong_1k.exr", 64, 4}})
    checkBrightBlocks(*ctx, *runner, name, reducedEnvironment(name, 64), allowed, block);
  // A face of 34 (17 blocks of 2 a side): a lane's run of 16 texels and a group's 4096 cross from
  // one face into the next; bright texels on every face, at its edges and corners too.
  prism::CubeImage edges = prism::makeCube(34);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < 34; ++j)
      for (uint32_t i = 0; i < 34; ++i) {
        const bool bright = (i * 7 + j * 13 + f * 5) % 23 == 0 || i == 33 || j == 0;
        for (int c = 0; c < 3; ++c) edges.faces[f].at(i, j, c) = bright ? 40.0f + float((i + j + c + f) % 9) : 0.5f + 0.01f * float(c);
        edges.faces[f].at(i, j, 3) = 1.0f;
      }
  checkBrightBlocks(*ctx, *runner, "a face of 34", edges, 1024, 2);
  EXPECT_THROW(prism::BrightSplitPass(*ctx, 64, 3), prism::Error);
}

TEST(BrightSplit, BlocksComeFromTheSourcesSize) {
  // auto: the list at 128 texels a side at most; a block that does not divide the face is halved.
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 64), 1u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 128), 1u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 255), 1u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 256), 2u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 384), 2u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 512), 4u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 2048), 4u);
  EXPECT_EQ(prism::brightBlockFor(prism::kBrightBlockAuto, 258), 2u);
  EXPECT_EQ(prism::brightBlockFor(4, 130), 2u);
  EXPECT_EQ(prism::brightBlockFor(2, 64), 2u);
  // The auto count is the list's own face area over 128: 128 at 256 in blocks of 2, as at 128.
  EXPECT_EQ(prism::autoBrightTexels(256, 2), 128u);
  EXPECT_EQ(prism::autoBrightTexels(512, 4), 128u);
  EXPECT_EQ(prism::autoBrightTexels(512, 2), 512u);
  EXPECT_EQ(prism::brightTexelsFor(prism::kBrightAuto, 256, 2), 128u);
}
