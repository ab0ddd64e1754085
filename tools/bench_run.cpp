#include <cstdio>

#include "base/atomic_file.h"
#include "base/error.h"
#include "io/paths.h"
#include "tools/bench.h"
#include "tools/floor_bench.h"
#include "tools/object_bench.h"
#include "tools/plot.h"
#include "tools/scene_bench.h"

namespace prism {

void runBench(const BenchOptions& options, const std::string& part) {
  if (part != "prefilter" && part != "scenes" && part != "objects" && part != "floors" && part != "all")
    throw Error("bench part '" + part + "' is none of prefilter, scenes, objects, floors, all");
  if (!options.outDir.empty()) requireDirectory(options.outDir);
  if (part == "prefilter" || part == "all") {
    auto rows = runPrefilterBench(options);
    std::printf("%s", formatPrefilterBench(rows).c_str());
    std::fflush(stdout);
    if (!options.outDir.empty()) {
      writePrefilterBench(options.outDir, rows);
      plotPrefilterBench(options.outDir / "prefilter_speed_vs_error.png", rows);
    }
  }
  if (part == "scenes" || part == "all") {
    SceneBenchOptions so;
    so.quick = options.quick;
    so.device = options.device;
    so.runs = options.runs;
    so.files = options.sceneFiles;
    so.env = options.env;
    auto rows = runSceneBench(so);
    std::printf("%s", formatSceneBench(rows).c_str());
    std::fflush(stdout);
    if (!options.outDir.empty()) {
      writeSceneBench(options.outDir, rows);
      plotSceneBench(options.outDir / "scene_speed_vs_error.png", rows);
    }
  }
  if (part == "objects" || part == "all") {
    ObjectBenchOptions oo;
    oo.quick = options.quick;
    oo.device = options.device;
    oo.runs = options.runs;
    oo.outDir = options.outDir;
    auto rows = runObjectBench(oo);
    std::printf("%s", formatObjectBench(rows).c_str());
    std::fflush(stdout);
    if (!options.outDir.empty()) writeObjectBench(options.outDir, rows);
  }
  if (part == "floors" || part == "all") {
    FloorBenchOptions fo;
    fo.quick = options.quick;
    fo.device = options.device;
    fo.runs = options.runs;
    const FloorBench bench = runFloorBench(fo);
    std::printf("%s", formatFloorBench(bench).c_str());
    std::fflush(stdout);
    if (!options.outDir.empty()) writeFloorBench(options.outDir, bench);
  }
}

}  // namespace prism
