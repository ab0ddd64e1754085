// What the prefilter's GPU tests share (test_prefilter.cpp, test_prefilter_sampling.cpp): the
// shipped environments reduced to test size, and one prefilter run of a source with its settings.
#pragma once
#include <cstdint>

#include "passes/prefilter_pass.h"
#include "vk/context.h"
#include "vk/transfer.h"

namespace prism::test {

// A shipped environment (assets/env) reduced to `size` texels per face by the same box filter the GPU uses.
CubeImage reducedEnvironment(const char* name, uint32_t size);

struct PrefilterResult {
  CubeMips levels;
  gpu::GpuSH sh;
  uint32_t outOfBudget = 0;  // the prefilter's invocations that ran out of the loop budget (PrefilterPass)
};

// `source` prefiltered with `settings`, the bright split where `bright` asks for one (filterPlan).
// `block`: the list's blocks (BrightSplitPass).
PrefilterResult prefilterWith(Context& ctx, CommandRunner& runner, const CubeImage& source, const PrefilterSettings& settings,
                              uint32_t bright, uint32_t block = 1);

// `source` prefiltered to `size` per face by the method and settings given, with the frame's bright
// split where `bright` asks for one (filterPlan), and its irradiance SH.
PrefilterResult prefilter(Context& ctx, CommandRunner& runner, const CubeImage& source, uint32_t size, PrefilterMethod method,
                          uint32_t samples, float growth = 2.0f, uint32_t bright = 64, uint32_t firstLevelSamples = 0,
                          bool sampleTables = true, bool subgroupRuns = true);

}  // namespace prism::test
