#include "tools/bake.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <sstream>

#include "base/atomic_file.h"
#include "frame/probe_file.h"
#include "io/environment_io.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

BakeReport runBake(const BakeOptions& options) {
  if (outputFormat(options.out) != ImageFormat::Exr) throw Error(options.out.string() + ": bake writes an OpenEXR cube map (.exr)");
  requireOutputDirectory(options.out);
  if (options.size == 0 || (options.size & (options.size - 1)) != 0)
    throw Error("--size " + std::to_string(options.size) + " must be a power of two");

  ContextOptions co;
  co.validation = co.syncValidation = options.validate;
  co.device = options.device;
  Context ctx(co);
  CommandRunner runner(ctx);

  // The source radiance cube is the environment's own cube (at its native resolution, with its box
  // mips): the prefilter reads it at per-sample LODs, the output has `size` texels per face.
  Environment env;
  env.file = options.env;
  EnvironmentMap source = loadEnvironment(ctx, runner, env);
  // The file's pixels lie on OpenEXR's grid (edge pixels on the cube's edges): each is computed at
  // its own direction, nothing is resampled on the way into the file.
  PrefilterSettings settings{options.size, options.levels, options.method, options.samples, options.sampleGrowth, {}, {}, PRISM_GRID_EDGES};
  settings.kappa = options.kappa;
  PrefilterPass prefilter(ctx, runner, settings);
  IrradiancePass irradiance(ctx, IrradiancePass::kFileFace);  // the file's attribute: from a fine level
  const uint32_t srcSize = source.cube.desc.width;
  const FilterPlan plan = filterPlan(options.brightTexels, prefilter, srcSize);
  std::optional<BrightSplitPass> split;
  if (plan.split) split.emplace(ctx, options.brightTexels);
  std::optional<CubeMoments> moments;
  if (plan.moments) moments.emplace(ctx, source.cube, prefilter.quadratureFinestMip(srcSize));

  BakeReport report;
  report.device = ctx.deviceName();
  report.warmUp = options.warmUp;
  report.sourceSize = source.cube.desc.width;
  report.roughness = prefilter.roughnessPerLevel();
  report.nonFiniteTexels = source.nonFinite;
  using Clock = std::chrono::steady_clock;
  // One run, timed as a user pays for it (first touches included); with warmUp, a first untimed run.
  for (int run = options.warmUp ? 0 : 1; run < 2; ++run) {
    report.passes.clear();
    auto timed = [&](const std::string& name, auto&& record) {
      VkCommandBuffer cmd = runner.begin();
      record(cmd);
      auto t0 = Clock::now();
      runner.submitAndWait();
      report.passes.push_back({name, std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), 0.0});
    };
    const MirrorTarget mirror = prefilter.mirrorTarget();
    if (plan.split)
      timed(plan.mirrorInSplit ? "bright split + level 0" : "bright split",
            [&](VkCommandBuffer cmd) { split->record(cmd, source.cube, plan.mirrorInSplit ? &mirror : nullptr); });
    if (plan.moments) timed("cells", [&](VkCommandBuffer cmd) { moments->record(cmd); });
    const std::optional<BrightSplit> out = split ? std::make_optional(split->output()) : std::nullopt;
    for (uint32_t level = plan.firstLevel(); level < prefilter.levels(); ++level)
      timed("prefilter " + std::to_string(level), [&](VkCommandBuffer cmd) {
        prefilter.recordLevels(cmd, source.cube, source.sampler, level, 1, out ? &*out : nullptr, moments ? &*moments : nullptr);
      });
    timed("irradiance SH", [&](VkCommandBuffer cmd) {
      if (moments) irradiance.record(cmd, *moments);  // from the cells, at their centroids
      else irradiance.record(cmd, source.cube, source.sampler);
    });
  }
  // Never a file with texels the device left wrong (shaders/loop_budget.glsl).
  if (const uint32_t spent = prefilter.invocationsOutOfBudget(runner); spent > 0) {
    char kappa[32];
    std::snprintf(kappa, sizeof kappa, "%g", options.kappa);
    throw Error("bake: " + std::to_string(spent) + " invocations of the prefilter ran out of the device's loop budget (" + ctx.deviceName() +
                " ends an invocation's loops after 65 535 iterations in all), which would leave their texels wrong; " +
                (options.method == PrefilterMethod::Quadrature ? std::string("raise --kappa (") + kappa + " here; the default 0.3 stays within it)"
                                                               : std::string("take fewer samples")));
  }
  CubeMips mips = prefilter.read(runner);
  CubeExrMeta meta = prefilterMeta(prefilter, irradiance);
  ctx.checkValidation("prism bake");  // never write the output of a run with validation errors
  writeCubeExr(options.out, mips, meta, true);
  return report;
}

std::string formatBakeReport(const BakeReport& r) {
  std::ostringstream s;
  char line[160];
  s << "device: " << r.device << "\n";
  s << "source cube: " << r.sourceSize << " texels per face";
  if (r.nonFiniteTexels) s << " (" << r.nonFiniteTexels << " non-finite texels set to 0)";
  s << "\nclock: fenced host clock (one submit-and-wait per pass), " << (r.warmUp ? "after one warm-up run" : "the only run")
    << "\n";
  std::snprintf(line, sizeof line, "  %-22s %10s %10s\n", "pass", "roughness", "ms");
  s << line;
  for (const auto& pass : r.passes) {
    unsigned level = 0;  // "prefilter L" has level L's roughness
    if (std::sscanf(pass.name.c_str(), "prefilter %u", &level) == 1 && level < r.roughness.size())
      std::snprintf(line, sizeof line, "  %-22s %10.4f %10.3f\n", pass.name.c_str(), r.roughness[level], pass.ms);
    else
      std::snprintf(line, sizeof line, "  %-22s %10s %10.3f\n", pass.name.c_str(), "", pass.ms);
    s << line;
  }
  double total = 0.0;
  for (const auto& pass : r.passes) total += pass.ms;
  std::snprintf(line, sizeof line, "  %-22s %10s %10.3f\n", "filtering, total", "", total);
  s << line;
  return s.str();
}

}  // namespace prism
