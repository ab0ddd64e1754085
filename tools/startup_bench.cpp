#include "tools/startup_bench.h"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/stats.h"
#include "frame/renderer.h"
#include "io/paths.h"
#include "tools/scene_input.h"
#include "vk/pipeline.h"

namespace prism {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// One renderer of `scene` from nothing to its third frame, with the pipelines' share.
StartupBenchRow measure(const Context& ctx, const Scene& scene, const RenderSettings& settings) {
  StartupBenchRow row;
  const PipelineCreationStats before = pipelineCreationStats();
  const Clock::time_point start = Clock::now();
  Renderer renderer(ctx, scene, settings);
  renderer.renderFrame(0.0, TimingClock::Fenced);
  row.firstFrameMs = msSince(start);
  const PipelineCreationStats after = pipelineCreationStats();
  row.pipelines = after.pipelines - before.pipelines;
  row.specializeMs = after.specializeMs - before.specializeMs;
  row.createMs = after.createMs - before.createMs;
  renderer.renderFrame(1.0 / 60.0, TimingClock::Fenced);
  const Clock::time_point third = Clock::now();
  renderer.renderFrame(2.0 / 60.0, TimingClock::Fenced);
  row.laterFrameMs = msSince(third);
  return row;
}

}  // namespace

std::vector<StartupBenchRow> runStartupBench(const StartupBenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  std::vector<std::filesystem::path> scenes = options.scenes;
  if (scenes.empty()) scenes = {defaultScenePath()};
  if (options.scenes.empty() && !options.quick) scenes.push_back(assetDirectory() / "scenes" / "materials.json");
  RenderSettings settings;
  settings.width = options.quick ? 160 : 1280;
  settings.height = options.quick ? 90 : 720;
  const bool was = specializesBeforeDriver();
  std::vector<StartupBenchRow> rows;
  for (const std::filesystem::path& file : scenes) {
    const Scene scene = loadSceneInput({file, {}, {}});
    for (bool beforeDriver : options.quick ? std::vector<bool>{true} : std::vector<bool>{true, false}) {
      setSpecializeBeforeDriver(beforeDriver);
      const uint32_t runs = beforeDriver ? std::max(options.runs, 1u) : 1u;
      std::vector<StartupBenchRow> measured;
      for (uint32_t k = 0; k < runs; ++k) measured.push_back(measure(ctx, scene, settings));
      setSpecializeBeforeDriver(was);
      auto med = [&](double StartupBenchRow::*field) {
        std::vector<double> v;
        for (const StartupBenchRow& r : measured) v.push_back(r.*field);
        return median(v);
      };
      StartupBenchRow row = measured.front();
      row.scene = file.filename().string();
      row.specialization = beforeDriver ? "SPIRV-Tools" : "driver";
      row.width = settings.width;
      row.height = settings.height;
      row.runs = runs;
      row.specializeMs = med(&StartupBenchRow::specializeMs);
      row.createMs = med(&StartupBenchRow::createMs);
      row.firstFrameMs = med(&StartupBenchRow::firstFrameMs);
      row.laterFrameMs = med(&StartupBenchRow::laterFrameMs);
      rows.push_back(row);
      std::fprintf(stderr, "  %-16s %-12s %3llu pipelines: specialize %8.1f ms, create %9.1f ms; first frame %9.1f ms\n",
                   row.scene.c_str(), row.specialization.c_str(), static_cast<unsigned long long>(row.pipelines), row.specializeMs,
                   row.createMs, row.firstFrameMs);
    }
  }
  ctx.checkValidation("prism bench");
  return rows;
}

std::string formatStartupBench(const std::vector<StartupBenchRow>& rows) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %-12s %9s %5s %9s %13s %11s %15s %14s\n", "scene", "specialized", "image", "runs", "pipelines",
                "specialize ms", "create ms", "first frame ms", "later frame ms");
  s << line;
  for (const StartupBenchRow& r : rows) {
    const std::string image = std::to_string(r.width) + "x" + std::to_string(r.height);
    std::snprintf(line, sizeof line, "%-16s %-12s %9s %5u %9llu %13.1f %11.1f %15.1f %14.1f\n", r.scene.c_str(), r.specialization.c_str(),
                  image.c_str(), r.runs, static_cast<unsigned long long>(r.pipelines), r.specializeMs, r.createMs, r.firstFrameMs,
                  r.laterFrameMs);
    s << line;
  }
  s << "(a renderer made and its first frame rendered, wall clock; the pipelines' specialization and creation\n"
       " summed, host clock; the default path's medians over the runs, the driver's one run)\n";
  return s.str();
}

void writeStartupBench(const std::filesystem::path& dir, const std::vector<StartupBenchRow>& rows) {
  requireDirectory(dir);
  std::ostringstream csv;
  csv << "scene,specialization,width,height,runs,pipelines,specialize_ms,create_ms,first_frame_ms,later_frame_ms\n";
  nlohmann::json j = nlohmann::json::array();
  for (const StartupBenchRow& r : rows) {
    csv << r.scene << "," << r.specialization << "," << r.width << "," << r.height << "," << r.runs << "," << r.pipelines << ","
        << r.specializeMs << "," << r.createMs << "," << r.firstFrameMs << "," << r.laterFrameMs << "\n";
    j.push_back({{"scene", r.scene}, {"specialization", r.specialization}, {"width", r.width}, {"height", r.height}, {"runs", r.runs},
                 {"pipelines", r.pipelines}, {"specializeMs", r.specializeMs}, {"createMs", r.createMs},
                 {"firstFrameMs", r.firstFrameMs}, {"laterFrameMs", r.laterFrameMs}});
  }
  writeTextAtomically(dir / "startup_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "startup_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
