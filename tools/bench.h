// prism bench: speed against error. This part sweeps the prefilter (method, sample count, growth)
// on the shipped environments and reports, per setting and level, the time (fenced host clock,
// median of several runs after a warm-up) next to the relative RMSE and energy error against the
// CPU double-precision reference (engine/reference).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace prism {

struct BenchOptions {
  bool quick = false;             // fewer settings, smaller sizes: under a minute
  std::filesystem::path outDir;   // bench.csv and bench.json are written here (empty: not written)
  std::string device;
  uint32_t runs = 5;              // timed runs per setting (median reported)
  // Prefilter settings to sweep instead of the built-in list, each "importance:[F/]S[xG][+B]" (S
  // samples at level 1, growth G per level, B bright texels; F: level 1's own count instead) or
  // "kernel"; the baseline always runs first.
  std::vector<std::string> settings;
  // Face sizes of the prefilter sweep's source and output (0: 64 and 32, --quick 32 and 16).
  uint32_t sourceSize = 0, outputSize = 0;
  // The scene sweep on these files (JSON scenes or glTF files) instead of the demo scenes; glTF
  // files are lit by `env` (default: the studio HDR).
  std::vector<std::filesystem::path> sceneFiles;
  std::filesystem::path env;
};

struct PrefilterBenchRow {
  std::string env, method;
  uint32_t samples = 0;  // importance samples (kernel: taps): level l >= 2 takes samples x growth^(l-1)
  uint32_t firstSamples = 0;  // level 1's own count (0: samples)
  float growth = 1.0f;
  uint32_t bright = 0;   // texels integrated exactly by the bright split (0: off)
  double splitMs = 0.0;  // median time of the split, or of quadrature's cells (once per source, not per level)
  uint32_t brightListed = 0;  // entries the split listed (at most `bright`)
  uint32_t brightBlock = 1;   // an entry's texels a side (BrightSplitPass; 1: a texel an entry)
  uint32_t sourceSize = 0, outputSize = 0, level = 0;
  float roughness = 0.0f;
  double ms = 0.0;             // median time of this level
  double relativeRMSE = 0.0;   // against the reference
  double energyError = 0.0;    // mean radiance relative to the source's, minus 1
  double energyErrorVsReference = 0.0;  // mean radiance relative to the reference level's, minus 1
};

// `prism bench`: the prefilter sweep ("prefilter"), the scene sweep ("scenes", tools/scene_bench.h)
// or both ("all"); each table is printed to stdout when its sweep is done and, with outDir, written
// there with its CSV, JSON and picture (tools/plot.h).
void runBench(const BenchOptions& options, const std::string& part);

std::vector<PrefilterBenchRow> runPrefilterBench(const BenchOptions& options);
std::string formatPrefilterBench(const std::vector<PrefilterBenchRow>& rows);
void writePrefilterBench(const std::filesystem::path& dir, const std::vector<PrefilterBenchRow>& rows);

}  // namespace prism
