// `prism bake`: offline prefiltering of a distant environment with the engine's compute passes,
// written as one mip-mapped OpenEXR cube map (frame/probe_file.h; docs/CONVENTIONS.md, README).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame/renderer.h"

namespace prism {

struct BakeOptions {
  std::filesystem::path env;  // lat-long .hdr/.exr, or an OpenEXR cube map
  std::filesystem::path out;  // .exr
  uint32_t size = 128;        // face size of the prefiltered cube
  uint32_t levels = 0;        // 0: the whole chain
  // Deterministic, within 1 % of the GGX integral on every level with alpha >= 0.05 for a sun and for
  // soft boxes alike (docs/BENCHMARKS.md, "The baked file at its own pixels").
  PrefilterMethod method = PrefilterMethod::Quadrature;
  uint32_t samples = 256;     // importance sampling (not the default method): the accurate setting (docs/BENCHMARKS.md)
  float sampleGrowth = 4.0f;
  float kappa = 0.3f;  // quadrature (PrefilterSettings::kappa)
  // Integrated exactly (PrefilterSettings::brightTexels; 0: off): offline, as many as the list holds.
  uint32_t brightTexels = PRISM_BRIGHT_CAPACITY;
  bool validate = false;
  std::string device;
  bool warmUp = false;  // run the whole filter once untimed first (times without first-touch costs; twice the work)
};

struct BakeReport {
  std::string device;
  uint32_t sourceSize = 0;  // face size of the source radiance cube the levels were filtered from
  std::vector<PassTiming> passes;  // fenced host clock: the one run (or, with warmUp, the second)
  bool warmUp = false;
  std::vector<float> roughness;
  size_t nonFiniteTexels = 0;
};

BakeReport runBake(const BakeOptions& options);
std::string formatBakeReport(const BakeReport& report);

}  // namespace prism
