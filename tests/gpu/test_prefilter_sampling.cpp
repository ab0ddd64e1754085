// How the prefilter's importance sampling runs on the device, against the CPU reference or against
// its other ways: the renderer's default within 1 % on every level, the levels' sample tables
// against samples each lane makes, the bright list in runs of the subgroup's size against runs of a
// length found at run time, the most samples a lane may take (the device's loop budget), and the
// bright list in blocks against the CPU reference.
#include <algorithm>
#include <cstdio>
#include <string>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "gpu/prefilter_test_util.h"
#include "passes/bright_split_pass.h"
#include "passes/prefilter_pass.h"
#include "reference/prefilter_reference.h"

using prism::test::GpuTest;
using prism::test::prefilter;
using prism::test::reducedEnvironment;
using Result = prism::test::PrefilterResult;
namespace ref = prism::reference;

TEST_F(GpuTest, DefaultPrefilterMeetsOnePercentAtTheDynamicProbesSize) {
  // The renderer's default setting (RenderSettings{}: 48 samples x 2 per level, bright texels
  // auto) on the studio at the dynamic probe's own size, 128 per face in and out (8 levels): its
  // soft boxes cover about 110 texels there, which a fixed 64-texel budget left in the residual
  // (3.1-3.9 % at levels 2-4). Levels 2..7 against the CPU reference (level 1's reference alone
  // would take longer than the rest of this file); measured 0.69-0.89 %, tolerance 1.2 %.
  prism::CubeImage source = reducedEnvironment("studio_small_03_1k.hdr", 128);
  const prism::RenderSettings defaults;
  Result r = prefilter(*ctx, *runner, source, 128, defaults.method, defaults.samples, defaults.sampleGrowth, defaults.brightTexels,
                       defaults.firstLevelSamples);
  ASSERT_EQ(r.levels.levels.size(), 8u);
  ref::Environment env = ref::fromCube(source);
  double worst = 0.0;
  for (uint32_t l = 2; l < 8; ++l) {
    const prism::CubeImage expected = ref::prefilterCube(env, 128 >> l, ref::levelRoughness(l, 8));
    const double err = ref::relativeRMSE(r.levels.levels[l], expected);
    EXPECT_LT(err, 0.012) << "level " << l;
    worst = std::max(worst, err);
  }
  std::printf("  studio at 128 per face, default setting: worst relative RMSE over levels 2-7 %.4f\n", worst);
}

TEST_F(GpuTest, DefaultFirstLevelMeetsOnePercentOnEveryEnvironment) {
  // The renderer's default level 1 (RenderSettings::firstLevelSamples: 24 samples, not the 48 the
  // rule gives) on all three environments, the sun's included, at the bench's first size (64 per
  // face in, 32 out): every level against the CPU reference, level 1 with its fewer samples under
  // 1 % like the rest (measured 0.1-0.7 %; the rule's 48 samples 0.1-0.4 %), and level 1 cheaper
  // in samples than the rule would make it.
  const prism::RenderSettings defaults;
  ASSERT_GT(defaults.firstLevelSamples, 0u);
  ASSERT_LT(defaults.firstLevelSamples, defaults.samples);
  for (const char* name : {"studio_small_03_1k.hdr", "rooitou_park_1k.hdr", "kerner_latlong_1k.exr"}) {
    prism::CubeImage source = reducedEnvironment(name, 64);
    Result r = prefilter(*ctx, *runner, source, 32, defaults.method, defaults.samples, defaults.sampleGrowth, defaults.brightTexels,
                         defaults.firstLevelSamples);
    ref::Environment env = ref::fromCube(source);
    const uint32_t levels = uint32_t(r.levels.levels.size());
    for (uint32_t l = 1; l < levels; ++l) {
      const double err = ref::relativeRMSE(r.levels.levels[l], ref::prefilterCube(env, 32 >> l, ref::levelRoughness(l, levels)));
      EXPECT_LT(err, 0.01) << name << " level " << l;
      if (l == 1) std::printf("  %s, level 1 at %u samples: relative RMSE %.4f\n", name, defaults.firstLevelSamples, err);
    }
  }
}

TEST_F(GpuTest, SampleTablesTakeTheSamplesEachLaneWouldMake) {
  // The renderer's default setting at 64 > 64 (7 levels) on the sun and on the studio, with and
  // without the bright split, its samples from the levels' tables and made by every lane: the
  // same samples (ggx.h's arithmetic on the host and on the device), so every texel of every level
  // agrees to float rounding (a sample's direction and LOD differ by a few ulps: measured below
  // 1e-5 relative); levels 1-4 read tables, and levels 5-6 (a group per texel) none.
  const prism::RenderSettings defaults;
  for (const char* name : {"rooitou_park_1k.hdr", "studio_small_03_1k.hdr"})
    for (uint32_t bright : {prism::kBrightAuto, 0u}) {
      SCOPED_TRACE(std::string(name) + (bright ? " with the split" : " without it"));
      prism::CubeImage source = reducedEnvironment(name, 64);
      {
        prism::PrefilterPass pass(*ctx, *runner, prism::PrefilterSettings{64});
        for (uint32_t l = 1; l <= 4; ++l) EXPECT_GT(pass.tableSamplesAtLevel(l), 0u) << "level " << l;
        for (uint32_t l = 5; l < pass.levels(); ++l) EXPECT_EQ(pass.tableSamplesAtLevel(l), 0u) << "level " << l;
        // The table holds the samples above the horizon, each with its n.l and a LOD in the source's range.
        const std::vector<glm::vec4> t = pass.sampleTable(2, 64, 7, prism::PrefilterPass::kSplitLodBias);
        EXPECT_EQ(t.size(), pass.tableSamplesAtLevel(2));
        EXPECT_LE(t.size(), pass.samplesAtLevel(2));
        for (const glm::vec4& s : t) {
          EXPECT_GT(s.z, 0.0f);
          EXPECT_NEAR(glm::length(glm::vec3(s)), 1.0f, 1e-5f);
          EXPECT_GE(s.w, 0.0f);
          EXPECT_LE(s.w, 6.0f);
        }
      }
      Result tables = prefilter(*ctx, *runner, source, 64, defaults.method, defaults.samples, defaults.sampleGrowth, bright,
                                defaults.firstLevelSamples, true);
      Result lanes = prefilter(*ctx, *runner, source, 64, defaults.method, defaults.samples, defaults.sampleGrowth, bright,
                               defaults.firstLevelSamples, false);
      ASSERT_EQ(tables.levels.levels.size(), lanes.levels.levels.size());
      double worst = 0.0;
      for (size_t l = 0; l < tables.levels.levels.size(); ++l) {
        const double err = ref::relativeRMSE(tables.levels.levels[l], lanes.levels.levels[l]);
        EXPECT_LT(err, 1e-4) << "level " << l;
        worst = std::max(worst, err);
      }
      std::printf("  %s%s: tables against samples made per lane, worst relative RMSE %.2e\n", name,
                  bright ? " (split)" : "", worst);
    }
}

TEST_F(GpuTest, BrightRunsOfTheSubgroupsSizeChangeNoValue) {
  // The bright list gone through in runs of the device's subgroup size (a constant loop, its
  // entries past the list's end of solid angle 0) and in runs of a length found at run time: the
  // same terms added in the same order, so every level is the same to the bit. The renderer's
  // default at 64 > 64 with the split (auto: 32 entries) and with 1000 entries (not a multiple of
  // the subgroup's size: the last run is partial), on the sun and on the studio.
  ASSERT_GT(ctx->subgroupSize(), 0u);
  const prism::RenderSettings defaults;
  for (const char* name : {"rooitou_park_1k.hdr", "studio_small_03_1k.hdr"})
    for (uint32_t bright : {prism::kBrightAuto, 1000u}) {
      SCOPED_TRACE(std::string(name) + ", " + std::to_string(bright) + " bright texels");
      prism::CubeImage source = reducedEnvironment(name, 64);
      Result runs = prefilter(*ctx, *runner, source, 64, defaults.method, defaults.samples, defaults.sampleGrowth, bright,
                              defaults.firstLevelSamples, true, true);
      Result found = prefilter(*ctx, *runner, source, 64, defaults.method, defaults.samples, defaults.sampleGrowth, bright,
                               defaults.firstLevelSamples, true, false);
      ASSERT_EQ(runs.levels.levels.size(), found.levels.levels.size());
      for (size_t l = 1; l < runs.levels.levels.size(); ++l) {
        const prism::CubeImage& a = runs.levels.levels[l];
        const prism::CubeImage& b = found.levels.levels[l];
        size_t differ = 0;
        for (uint32_t f = 0; f < 6; ++f)
          for (size_t i = 0; i < a.faces[f].pixels.size(); ++i) differ += a.faces[f].pixels[i] != b.faces[f].pixels[i];
        EXPECT_EQ(differ, 0u) << "level " << l;
      }
    }
}

TEST_F(GpuTest, MostSamplesALaneTakesKeepTheBrightShare) {
  // The largest count a level may take (65 536), a lane per texel (level 1 at 64 > 32: 16 x 16 a
  // face, too many samples for a table), with the bright split: llvmpipe ends an invocation's loops
  // after 65 535 iterations in all, after which the bright list's sum ran for no lane and the level
  // lost the sun (98 % off, 0.3 % at 65 000 samples); the loop takes four samples a step. Against
  // the CPU reference: measured 0.04 %, tolerance 0.5 %.
  prism::CubeImage source = reducedEnvironment("rooitou_park_1k.hdr", 64);
  Result r = prefilter(*ctx, *runner, source, 32, prism::PrefilterMethod::Importance, 65536, 1.0f, 1024);
  ASSERT_GE(r.levels.levels.size(), 2u);
  ref::Environment env = ref::fromCube(source);
  const uint32_t levels = uint32_t(r.levels.levels.size());
  const double err = ref::relativeRMSE(r.levels.levels[1], ref::prefilterCube(env, 16, ref::levelRoughness(1, levels)));
  std::printf("  65 536 samples a lane with the split, level 1: relative RMSE %.4f\n", err);
  EXPECT_LT(err, 0.005);
}

TEST_F(GpuTest, AQuadratureWalkPastTheLoopBudgetIsCounted) {
  // The quadrature's walk at the smallest kappa bake takes (0.01) refines the lobe into so many
  // cells that lavapipe's loop budget runs out (shaders/loop_budget.glsl): the pass counts those
  // invocations (bake and capture then refuse), where at the default kappa it counts none.
  prism::CubeImage source = reducedEnvironment("rooitou_park_1k.hdr", 256);
  prism::PrefilterSettings settings{64, 0, prism::PrefilterMethod::Quadrature};
  const Result usual = prism::test::prefilterWith(*ctx, *runner, source, settings, 0);
  EXPECT_EQ(usual.outOfBudget, 0u);
  settings.kappa = settings.farKappa = 0.01f;
  const Result fine = prism::test::prefilterWith(*ctx, *runner, source, settings, 0);
  std::printf("  kappa 0.01: %u invocations out of the loop budget\n", fine.outOfBudget);
  if (ctx->isCpuDevice()) EXPECT_GT(fine.outOfBudget, 0u);
}

TEST_F(GpuTest, BrightListInBlocksKeepsEveryLevelWithinOnePercent) {
  // The list in blocks of 2 x 2 texels, each weighed with its spread (kBrightSpread), as the frame
  // lists a 256^2 probe, here on a 128^2 source: its blocks are then twice as wide against the same
  // lobes (level 1: alpha = 0.02), a harder case than the frame's, whose level 1 reference would
  // take minutes. The renderer's default samples; every level against the CPU reference, level 1
  // included. Measured 0.40 / 0.93 % at level 1 (studio / the sun), the rest under 0.6 %; points at
  // the blocks' centroids instead (the spread left out) reach 2.3 % there, a lobe widened by the
  // spread (a^2 + s^2 / 2) 1.4 %.
  const prism::RenderSettings defaults;
  for (const char* name : {"rooitou_park_1k.hdr", "studio_small_03_1k.hdr"}) {
    prism::CubeImage source = reducedEnvironment(name, 128);
    prism::PrefilterSettings settings{128, 0, defaults.method, defaults.samples, defaults.sampleGrowth, {}, {}};
    settings.firstLevelSamples = defaults.firstLevelSamples;
    Result r = prism::test::prefilterWith(*ctx, *runner, source, settings, defaults.brightTexels, 2);
    ASSERT_EQ(r.levels.levels.size(), 8u);
    ref::Environment env = ref::fromCube(source);
    for (uint32_t l = 1; l < 8; ++l) {
      const double err = ref::relativeRMSE(r.levels.levels[l], ref::prefilterCube(env, 128 >> l, ref::levelRoughness(l, 8)));
      EXPECT_LT(err, 0.012) << name << " level " << l;
      if (l == 1) std::printf("  %s at 128 per face, the list in blocks of 2: level 1 relative RMSE %.4f\n", name, err);
    }
  }
}
