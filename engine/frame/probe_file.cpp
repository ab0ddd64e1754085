#include "frame/probe_file.h"

#include <optional>

#include "frame/frame_plan.h"

namespace prism {

CubeExrMeta prefilterMeta(const PrefilterPass& prefilter, const IrradiancePass& irradiance) {
  CubeExrMeta meta;
  meta.roughness = prefilter.roughnessPerLevel();
  const gpu::GpuSH sh = irradiance.read();
  for (const auto& c : sh.coeffs) meta.irradianceSH.insert(meta.irradianceSH.end(), {c.r, c.g, c.b});
  return meta;
}

ProbeFile filterForFile(const Context& ctx, CommandRunner& runner, const Image& source, VkSampler sampler,
                        const PrefilterSettings& settings, uint32_t brightTexels, uint32_t brightBlock) {
  PrefilterSettings s = settings;
  s.grid = PRISM_GRID_EDGES;
  s.computedLevels.clear();  // every level: a file has no frame plan
  PrefilterPass prefilter(ctx, runner, s);
  const FilterPlan plan = filterPlan(brightTexels, prefilter, source.desc.width);
  std::optional<BrightSplitPass> split;
  if (plan.split) split.emplace(ctx, brightTexels, brightBlock);
  std::optional<CubeMoments> moments;
  if (plan.moments) moments.emplace(ctx, source, prefilter.quadratureFinestMip(source.desc.width));
  IrradiancePass irradiance(ctx, IrradiancePass::kFileFace);
  VkCommandBuffer cmd = runner.begin();
  recordFilter(cmd, plan, split ? &*split : nullptr, prefilter, source, sampler, moments ? &*moments : nullptr);
  if (moments) irradiance.record(cmd, *moments);
  else irradiance.record(cmd, source, sampler);
  runner.submitAndWait();
  return {prefilter.read(runner), prefilterMeta(prefilter, irradiance)};
}

}  // namespace prism
