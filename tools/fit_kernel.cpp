#include "tools/fit_kernel.h"

#include <cstdio>
#include <sstream>

#include "io/environment_io.h"
#include "io/paths.h"
#include "vk/check.h"

namespace prism {

reference::KernelTable runFitKernel(FitKernelOptions& o) {
  CubeImage training = loadEnvironmentFile(o.env).cube;
  if (training.size < o.trainSize)
    throw Error(o.env.string() + ": its cube (" + std::to_string(training.size) + " per face) is smaller than --train-size");
  if (o.minLevels > o.maxLevels) throw Error("--min-levels is larger than --max-levels");
  std::vector<CubeImage> sizes;
  for (const CubeImage& level : cubeMipChain(training).levels)
    if (level.size == o.trainSize || 2 * level.size == o.trainSize) sizes.push_back(level);
  if (sizes.empty()) throw Error("--train-size " + std::to_string(o.trainSize) + " must be a power of two");
  if (o.out.empty()) o.out = defaultKernelTablePath();
  reference::KernelTable table = reference::fitKernelTable(
      sizes, o.env.filename().string() + " at " + std::to_string(o.trainSize) + " and " + std::to_string(o.trainSize / 2) +
                 " per face",
      o.taps, o.minLevels, o.maxLevels, o.directions);
  reference::writeKernelTable(o.out, table);
  return table;
}

std::string formatFitReport(const reference::KernelTable& table) {
  std::ostringstream s;
  s << "relative RMSE on the training set, importance weights -> fitted weights and LOD bias:\n";
  for (const auto& [levels, kernels] : table.levels) {
    char line[32];
    std::snprintf(line, sizeof line, "  %2u levels:", levels);
    s << line;
    for (const auto& k : kernels) {
      std::snprintf(line, sizeof line, " %.3f->%.3f", k.trainingErrorBefore, k.trainingErrorAfter);
      s << line;
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace prism
