// prism bench, the startup part: what a renderer costs before its first image, with the
// specialization constants applied by SPIRV-Tools before the driver (the default; vk/specialize.h)
// and by the driver (VkSpecializationInfo). Per scene and path: the pipelines made, their
// specialization and creation time (host clock, summed), the renderer's construction plus its
// first frame (wall clock: the pipelines, the uploads, the first frame's own compiles and work),
// and a later frame for comparison. The driver path is run once (it takes seconds a pipeline on
// lavapipe), the default path's times are medians of the runs.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism {

struct StartupBenchOptions {
  std::string device;
  uint32_t runs = 5;
  bool quick = false;  // the demo only, 160x90, the default path only
  std::vector<std::filesystem::path> scenes;  // empty: the dynamic demo and the materials scene
};

struct StartupBenchRow {
  std::string scene;
  std::string specialization;  // "SPIRV-Tools" or "driver"
  uint32_t width = 0, height = 0, runs = 0;
  uint64_t pipelines = 0;
  double specializeMs = 0.0, createMs = 0.0;  // all its pipelines, summed
  double firstFrameMs = 0.0;  // construction and the first frame, wall clock
  double laterFrameMs = 0.0;  // the third frame, wall clock
};

std::vector<StartupBenchRow> runStartupBench(const StartupBenchOptions& options);
std::string formatStartupBench(const std::vector<StartupBenchRow>& rows);
// startup_bench.csv and .json in `dir`.
void writeStartupBench(const std::filesystem::path& dir, const std::vector<StartupBenchRow>& rows);

}  // namespace prism
