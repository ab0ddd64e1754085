#include <cstdio>

#include "base/atomic_file.h"
#include "base/error.h"
#include "io/paths.h"
#include "tools/bench.h"
#include "tools/floor_bench.h"
#include "tools/object_bench.h"
#include "tools/plot.h"
#include "tools/scene_bench.h"
#include "tools/slicing_bench.h"
#include "tools/startup_bench.h"

namespace prism {
namespace {

// A part's options with what every part shares (--quick, --device, --runs).
template <class PartOptions>
PartOptions partOptions(const BenchOptions& options) {
  PartOptions o;
  o.quick = options.quick;
  o.device = options.device;
  o.runs = options.runs;
  return o;
}

// A part's table, printed as soon as the part is done.
void printTable(const std::string& table) {
  std::printf("%s", table.c_str());
  std::fflush(stdout);
}

}  // namespace

void runBench(const BenchOptions& options, const std::string& part) {
  if (part != "prefilter" && part != "scenes" && part != "objects" && part != "floors" && part != "slicing" &&
      part != "startup" && part != "all")
    throw Error("bench part '" + part + "' is none of prefilter, scenes, objects, floors, slicing, startup, all");
  const bool write = !options.outDir.empty();
  if (write) requireDirectory(options.outDir);
  if (part == "prefilter" || part == "all") {
    auto rows = runPrefilterBench(options);
    printTable(formatPrefilterBench(rows));
    if (write) {
      writePrefilterBench(options.outDir, rows);
      plotPrefilterBench(options.outDir / "prefilter_speed_vs_error.png", rows);
    }
  }
  if (part == "scenes" || part == "all") {
    auto so = partOptions<SceneBenchOptions>(options);
    so.files = options.sceneFiles;
    so.env = options.env;
    auto rows = runSceneBench(so);
    printTable(formatSceneBench(rows));
    if (write) {
      writeSceneBench(options.outDir, rows);
      plotSceneBench(options.outDir / "scene_speed_vs_error.png", rows);
    }
  }
  if (part == "objects" || part == "all") {
    auto oo = partOptions<ObjectBenchOptions>(options);
    oo.outDir = options.outDir;
    auto rows = runObjectBench(oo);
    printTable(formatObjectBench(rows));
    if (write) writeObjectBench(options.outDir, rows);
  }
  if (part == "floors" || part == "all") {
    const FloorBench bench = runFloorBench(partOptions<FloorBenchOptions>(options));
    printTable(formatFloorBench(bench));
    if (write) writeFloorBench(options.outDir, bench);
  }
  if (part == "slicing" || part == "all") {
    auto so = partOptions<SlicingBenchOptions>(options);
    if (!options.sceneFiles.empty()) so.scene = options.sceneFiles.front();
    const auto rows = runSlicingBench(so);
    printTable(formatSlicingBench(rows));
    if (write) writeSlicingBench(options.outDir, rows);
  }
  if (part == "startup" || part == "all") {
    auto so = partOptions<StartupBenchOptions>(options);
    so.scenes = options.sceneFiles;
    const auto rows = runStartupBench(so);
    printTable(formatStartupBench(rows));
    if (write) writeStartupBench(options.outDir, rows);
  }
}

}  // namespace prism
