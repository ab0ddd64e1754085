#include "tools/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/stats.h"
#include "frame/frame_plan.h"
#include "io/environment_io.h"
#include "io/paths.h"
#include "passes/environment.h"
#include "frame/renderer.h"
#include "passes/prefilter_pass.h"
#include "reference/kernel_fit.h"
#include "reference/prefilter_reference.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {
namespace {

struct Setting {
  PrefilterMethod method;
  uint32_t samples;
  float growth;
  uint32_t bright = 0;  // texels integrated exactly (the bright split); 0: off
  uint32_t first = 0;   // level 1's own sample count (PrefilterSettings::firstLevelSamples); 0: samples
  uint32_t block = kBrightBlockAuto;  // the list's blocks (BrightSplitPass): 1, 2, 4 or auto, the frame's
};

// "importance:64x2+64", "importance:24/48x2+auto", "importance:1024", "kernel", "quadrature" (see
// BenchOptions::settings).
Setting parseSetting(const std::string& text) {
  const auto colon = text.find(':');
  Setting s{parseMethod(text.substr(0, colon)), 1024, 1.0f, 0};
  if (s.method == PrefilterMethod::Kernel || s.method == PrefilterMethod::Quadrature) {
    if (colon != std::string::npos)
      throw Error("bench setting '" + text + "': the " + methodName(s.method) + " method takes no parameters");
    s.samples = 0;
    return s;
  }
  const std::string form = "importance:[FIRST/]SAMPLES[xGROWTH][+BRIGHT[@BLOCK]]";
  if (colon == std::string::npos) throw Error("bench setting '" + text + "': expected " + form);
  unsigned samples = 0, bright = 0, first = 0;
  float growth = 1.0f;
  char x = 0, plus = 0;
  int used = 0;
  const std::string rest = text.substr(colon + 1);
  const char* c = rest.c_str();
  bool ok = std::sscanf(c, "%u%n", &samples, &used) == 1;
  c += used;
  if (ok && *c == '/') {
    first = samples;
    ok = std::sscanf(c + 1, "%u%n", &samples, &used) == 1, c += 1 + used;
  }
  if (ok && *c == 'x') ok = std::sscanf(c, "%c%f%n", &x, &growth, &used) == 2, c += used;
  if (ok && std::strncmp(c, "+auto", 5) == 0) bright = kBrightAuto, c += 5;
  else if (ok && *c == '+') ok = std::sscanf(c, "%c%u%n", &plus, &bright, &used) == 2, c += used;
  unsigned block = kBrightBlockAuto;
  bool blockOk = true;
  if (ok && bright > 0 && *c == '@') {
    ok = std::sscanf(c + 1, "%u%n", &block, &used) == 1, c += 1 + used;
    blockOk = block == 1 || block == 2 || block == 4;
  }
  if (!ok || *c != 0 || samples < 1 || samples > 65536 || first > 65536 || !(growth >= 1.0f && growth <= 16.0f) ||
      (bright > PRISM_BRIGHT_CAPACITY && bright != kBrightAuto) || !blockOk)
    throw Error("bench setting '" + text + "': expected " + form + " with 1 <= SAMPLES <= 65536, FIRST at most 65536, 1 <= GROWTH <= 16, BRIGHT auto or at most " +
                std::to_string(PRISM_BRIGHT_CAPACITY) + ", BLOCK 1, 2 or 4 (default: the frame's, from the source's size)");
  s.block = block;
  s.first = first;
  s.samples = samples;
  s.growth = growth;
  s.bright = bright;
  return s;
}

constexpr uint32_t kAuto = kBrightAuto;  // (shorter in the tables below)

// One sweep: every setting on every environment, the source reduced to `sourceSize` per face,
// the output `outputSize` per face (all its levels).
void runSweep(Context& ctx, CommandRunner& runner, uint32_t sourceSize, uint32_t outputSize, const std::vector<Setting>& settings,
              const std::vector<const char*>& envs, uint32_t runs, std::vector<PrefilterBenchRow>& rows) {
  if (outputSize > sourceSize || (sourceSize & (sourceSize - 1)) || (outputSize & (outputSize - 1)))
    throw Error("bench: the source and output face sizes must be powers of two, the output at most the source (got " +
                std::to_string(sourceSize) + " and " + std::to_string(outputSize) + ")");
  for (const char* name : envs) {
    CubeMips chain = cubeMipChain(loadEnvironmentFile(assetDirectory() / "env" / name).cube);
    CubeImage source;
    for (const CubeImage& level : chain.levels)
      if (level.size == sourceSize) source = level;
    reference::Environment env = reference::fromCube(source);
    glm::dvec3 sourceMean = reference::meanRadiance(env);
    EnvironmentMap gpuSource = uploadEnvironment(ctx, runner, source);
    const uint32_t levels = mipCount(outputSize);
    std::vector<CubeImage> expected;
    for (uint32_t l = 0; l < levels; ++l)
      expected.push_back(l == 0 ? chain.levels.at(size_t(std::log2(double(chain.levels[0].size) / outputSize)))
                                : reference::prefilterCube(env, outputSize >> l, reference::levelRoughness(l, levels)));
    // Every setting's pass exists at once and the runs go round the settings, so a burst of load
    // on the shared machine spreads over all of them instead of skewing one setting's median.
    struct Passes {
      PrefilterPass prefilter;
      FilterPlan plan;
      std::optional<BrightSplitPass> split;
      std::optional<CubeMoments> moments;  // quadrature's cells (timed as the split is: once per source)
    };
    std::vector<std::unique_ptr<Passes>> passes;
    for (const Setting& s : settings) {
      PrefilterSettings ps{outputSize, 0, s.method, std::max(1u, s.samples), s.growth, {}, {}};
      ps.firstLevelSamples = s.first;
      std::unique_ptr<Passes> p(new Passes{PrefilterPass(ctx, runner, ps), {}, {}});
      p->plan = filterPlan(s.bright, p->prefilter, sourceSize);
      if (p->plan.split) p->split.emplace(ctx, s.bright, s.block);
      if (p->plan.moments) p->moments.emplace(ctx, gpuSource.cube, p->prefilter.quadratureFinestMip(sourceSize));
      passes.push_back(std::move(p));
    }
    std::vector<std::vector<std::vector<double>>> levelTimes(settings.size(), std::vector<std::vector<double>>(levels));
    std::vector<std::vector<double>> splitTimesOf(settings.size());
    for (uint32_t run = 0; run <= runs; ++run) {  // run 0 is the warm-up
      for (size_t k = 0; k < settings.size(); ++k) {
        Passes& p = *passes[k];
        const MirrorTarget mirror = p.prefilter.mirrorTarget();
        if (p.plan.split) {
          VkCommandBuffer cmd = runner.begin();
          p.split->record(cmd, gpuSource.cube, p.plan.mirrorInSplit ? &mirror : nullptr);
          auto t0 = std::chrono::steady_clock::now();
          runner.submitAndWait();
          if (run > 0) splitTimesOf[k].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        if (p.moments) {
          VkCommandBuffer cmd = runner.begin();
          p.moments->record(cmd);
          auto t0 = std::chrono::steady_clock::now();
          runner.submitAndWait();
          if (run > 0) splitTimesOf[k].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        const std::optional<BrightSplit> split = p.split ? std::make_optional(p.split->output()) : std::nullopt;
        for (uint32_t l = 0; l < levels; ++l) {
          VkCommandBuffer cmd = runner.begin();
          if (l >= p.plan.firstLevel())
            p.prefilter.recordLevels(cmd, gpuSource.cube, gpuSource.sampler, l, 1, split ? &*split : nullptr,
                                     p.moments ? &*p.moments : nullptr);
          auto t0 = std::chrono::steady_clock::now();
          runner.submitAndWait();
          if (run > 0) levelTimes[k][l].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
      }
    }
    for (size_t k = 0; k < settings.size(); ++k) {
      const Setting& s = settings[k];
      const Passes& p = *passes[k];
      const std::vector<std::vector<double>>& times = levelTimes[k];
      const std::vector<double>& splitTimes = splitTimesOf[k];
      const uint32_t listed = p.split ? p.split->readHeader(runner).info.x : 0;
      for (uint32_t l = 0; l < levels; ++l) {
        CubeImage got = readbackCube(ctx, runner, p.prefilter.cube(), PrefilterPass::kReadyState, l);
        glm::dvec3 mean = reference::meanRadiance(got);
        PrefilterBenchRow row;
        row.env = name;
        row.method = std::string(methodName(s.method)) + (s.bright > 0 ? "+split" : "");
        row.brightBlock = s.bright > 0 ? brightBlockFor(s.block, sourceSize) : 1;
        row.bright = s.bright > 0 ? brightTexelsFor(s.bright, sourceSize, row.brightBlock) : 0;
        row.splitMs = splitTimes.empty() ? 0.0 : median(splitTimes);
        row.brightListed = listed;
        row.samples = s.method == PrefilterMethod::Kernel ? 32 : s.method == PrefilterMethod::Quadrature ? 0 : s.samples;
        row.growth = s.growth;
        row.firstSamples = s.method == PrefilterMethod::Importance ? s.first : 0;
        row.sourceSize = sourceSize;
        row.outputSize = outputSize >> l;
        row.level = l;
        row.roughness = levelRoughness(l, levels);
        row.ms = median(times[l]);
        row.relativeRMSE = reference::relativeRMSE(got, expected[l]);
        row.energyError = (mean.r + mean.g + mean.b) / (sourceMean.r + sourceMean.g + sourceMean.b) - 1.0;
        // The reference's own mean at this level's texel centres differs from the source's too (a
        // coarse level is a coarse quadrature of the filtered sphere): the error against it is ours.
        const glm::dvec3 refMean = reference::meanRadiance(expected[l]);
        row.energyErrorVsReference = (mean.r + mean.g + mean.b) / (refMean.r + refMean.g + refMean.b) - 1.0;
        rows.push_back(row);
      }
    }
  }
}

}  // namespace

std::vector<PrefilterBenchRow> runPrefilterBench(const BenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  CommandRunner runner(ctx);
  const Setting baseline{PrefilterMethod::Importance, 1024, 1.0f};  // 1024 samples on every level, no split
  std::vector<Setting> settings = {
      baseline,
      {PrefilterMethod::Importance, 16, 1.0f},    {PrefilterMethod::Importance, 64, 1.0f},
      {PrefilterMethod::Importance, 64, 2.0f},    {PrefilterMethod::Importance, 64, 4.0f},
      {PrefilterMethod::Importance, 256, 4.0f},   {PrefilterMethod::Kernel, 0, 1.0f},
      // The floor: one sample per texel, no split: what any method pays at this size for its
      // dispatches and their submit-and-wait (the fenced clock), whatever its samples.
      {PrefilterMethod::Importance, 1, 1.0f},
      // The bright split: the brightest texels integrated exactly, the samples see the rest. The
      // default (48 x 2 + auto), the previous one (64 x 2 + 64), the bake default (256 x 4 + 1024).
      {PrefilterMethod::Importance, 16, 2.0f, kAuto}, {PrefilterMethod::Importance, 32, 2.0f, kAuto},
      {PrefilterMethod::Importance, 48, 2.0f, kAuto}, {PrefilterMethod::Importance, 64, 2.0f, 64},
      {PrefilterMethod::Importance, 64, 2.0f, 256},   {PrefilterMethod::Importance, 64, 4.0f, 256},
      {PrefilterMethod::Importance, 256, 4.0f, 1024},
      // The quadrature over the source's cells (bake's default): deterministic, no samples.
      {PrefilterMethod::Quadrature, 0, 1.0f},
      // The default since 2026-12-23: 48 x 2 + auto with 24 samples at level 1 (48 x 2 + auto
      // above is the one before).
      {PrefilterMethod::Importance, RenderSettings{}.samples, RenderSettings{}.sampleGrowth, kAuto, RenderSettings{}.firstLevelSamples}};
  // At the dynamic probe's size (128 per face, 8 levels): the bright areas cover 4x the texels.
  std::vector<Setting> probeSettings = {baseline, settings[3], settings[7], settings[10], settings[16], settings[11], settings[14], settings[15]};
  if (options.quick) settings = {settings[0], settings[3], settings[5], settings[6], settings[10], settings[16], settings[14], settings[15]};
  const bool custom = !options.settings.empty() || options.sourceSize || options.outputSize;
  if (!options.settings.empty()) {
    settings = {baseline};
    for (const std::string& text : options.settings) settings.push_back(parseSetting(text));
  }
  std::vector<const char*> envs = {"rooitou_park_1k.hdr", "studio_small_03_1k.hdr", "kerner_latlong_1k.exr"};
  if (options.quick) envs.pop_back();
  std::vector<PrefilterBenchRow> rows;
  runSweep(ctx, runner, options.sourceSize ? options.sourceSize : options.quick ? 32 : 64,
           options.outputSize ? options.outputSize : options.quick ? 16 : 32, settings, envs, options.runs, rows);
  if (!options.quick && !custom) runSweep(ctx, runner, 128, 128, probeSettings, envs, options.runs, rows);
  return rows;
}

std::string formatPrefilterBench(const std::vector<PrefilterBenchRow>& rows) {
  // One line per (environment, setting): total time, worst level error, worst energy error,
  // then the per-level errors.
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %7s %-16s %7s %6s %6s %6s %9s %10s %9s %9s  %s\n", "environment", "size", "method", "samples",
                "growth", "bright", "listed", "total ms", "worst RMSE", "worst E", "E vs ref", "relative RMSE per level (level 0 = mirror)");
  s << line;
  for (size_t i = 0; i < rows.size();) {
    size_t j = i;
    double total = rows[i].splitMs, worst = 0.0, worstE = 0.0, worstER = 0.0;  // the split runs once per source
    std::string levels;
    for (; j < rows.size() && rows[j].env == rows[i].env && rows[j].sourceSize == rows[i].sourceSize && rows[j].method == rows[i].method &&
           rows[j].samples == rows[i].samples && rows[j].growth == rows[i].growth && rows[j].bright == rows[i].bright &&
           rows[j].firstSamples == rows[i].firstSamples && rows[j].brightBlock == rows[i].brightBlock;
         ++j) {
      total += rows[j].ms;
      if (rows[j].level > 0) {
        worst = std::max(worst, rows[j].relativeRMSE);
        worstE = std::max(worstE, std::abs(rows[j].energyError));
        worstER = std::max(worstER, std::abs(rows[j].energyErrorVsReference));
      }
      char e[16];
      std::snprintf(e, sizeof e, " %.3f", rows[j].relativeRMSE);
      levels += e;
    }
    const std::string size = std::to_string(rows[i].sourceSize) + ">" + std::to_string(rows[i].outputSize << rows[i].level);
    const std::string samples = (rows[i].firstSamples ? std::to_string(rows[i].firstSamples) + "/" : "") + std::to_string(rows[i].samples);
    // (A list of blocks: its entries and their side, "128@2".)
    const std::string bright = std::to_string(rows[i].bright) + (rows[i].brightBlock > 1 ? "@" + std::to_string(rows[i].brightBlock) : "");
    std::snprintf(line, sizeof line, "%-24s %7s %-16s %7s %6.3g %6s %6u %9.2f %10.4f %9.4f %9.4f %s\n", rows[i].env.c_str(),
                  size.c_str(), rows[i].method.c_str(), samples.c_str(), rows[i].growth, bright.c_str(), rows[i].brightListed, total, worst, worstE,
                  worstER, levels.c_str());
    s << line;
    i = j;
  }
  s << "(errors against the CPU reference: every source texel summed with its exact solid angle in double\n"
       " precision, no sampling, so the reference has no noise of its own)\n";
  return s.str();
}

void writePrefilterBench(const std::filesystem::path& dir, const std::vector<PrefilterBenchRow>& rows) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir.string() + ": no such directory");
  std::ostringstream csv;  // written whole or not at all, below
  csv << "env,method,samples,growth,bright,bright_listed,split_ms,source_size,output_size,level,roughness,ms,relative_rmse,energy_error,"
         "energy_error_vs_reference,first_level_samples,bright_block\n";
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    csv << r.env << "," << r.method << "," << r.samples << "," << r.growth << "," << r.bright << "," << r.brightListed << "," << r.splitMs << ","
        << r.sourceSize << "," << r.outputSize
        << "," << r.level << "," << r.roughness << "," << r.ms << "," << r.relativeRMSE << "," << r.energyError << ","
        << r.energyErrorVsReference << "," << r.firstSamples << "," << r.brightBlock << "\n";
    j.push_back({{"env", r.env}, {"method", r.method}, {"samples", r.samples}, {"growth", r.growth},
                 {"bright", r.bright}, {"brightListed", r.brightListed}, {"splitMs", r.splitMs},
                 {"sourceSize", r.sourceSize}, {"outputSize", r.outputSize}, {"level", r.level},
                 {"roughness", r.roughness}, {"ms", r.ms}, {"relativeRMSE", r.relativeRMSE},
                 {"energyError", r.energyError}, {"energyErrorVsReference", r.energyErrorVsReference},
                 {"firstLevelSamples", r.firstSamples}, {"brightBlock", r.brightBlock}});
  }
  writeTextAtomically(dir / "prefilter_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "prefilter_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
