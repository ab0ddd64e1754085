#include "gpu/prefilter_test_util.h"

#include <optional>
#include <stdexcept>

#include "frame/frame_plan.h"
#include "io/environment_io.h"
#include "io/paths.h"
#include "passes/bright_split_pass.h"
#include "passes/cube_moments.h"
#include "passes/environment.h"
#include "passes/irradiance_pass.h"

namespace prism::test {

CubeImage reducedEnvironment(const char* name, uint32_t size) {
  prism::CubeMips mips = prism::cubeMipChain(prism::loadEnvironmentFile(prism::assetDirectory() / "env" / name).cube);
  for (const auto& level : mips.levels)
    if (level.size == size) return level;
  throw std::runtime_error("no such level");
}

PrefilterResult prefilter(Context& ctx, CommandRunner& runner, const CubeImage& source, uint32_t size, PrefilterMethod method,
                          uint32_t samples, float growth, uint32_t bright, uint32_t firstLevelSamples, bool sampleTables,
                          bool subgroupRuns) {
  prism::PrefilterSettings settings{size, 0, method, samples, growth, {}, {}};
  settings.firstLevelSamples = firstLevelSamples;
  settings.sampleTables = sampleTables;
  settings.subgroupRuns = subgroupRuns;
  return prefilterWith(ctx, runner, source, settings, bright);
}

PrefilterResult prefilterWith(Context& ctx, CommandRunner& runner, const CubeImage& source, const PrefilterSettings& settings,
                              uint32_t bright, uint32_t block) {
  prism::EnvironmentMap env = prism::uploadEnvironment(ctx, runner, source);
  prism::PrefilterPass pass(ctx, runner, settings);
  prism::IrradiancePass irradiance(ctx);
  const prism::FilterPlan plan = prism::filterPlan(bright, pass, source.size);
  std::optional<prism::BrightSplitPass> split;
  if (plan.split) split.emplace(ctx, bright, block);
  std::optional<prism::CubeMoments> moments;
  if (plan.moments) moments.emplace(ctx, env.cube);
  VkCommandBuffer cmd = runner.begin();
  prism::recordFilter(cmd, plan, split ? &*split : nullptr, pass, env.cube, env.sampler, moments ? &*moments : nullptr);
  irradiance.record(cmd, env.cube, env.sampler);
  runner.submitAndWait();
  return {pass.read(runner), irradiance.read(), pass.invocationsOutOfBudget(runner)};
}

}  // namespace prism::test
