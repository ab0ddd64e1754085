// prism fit-kernel: the offline fit of the fixed-kernel prefilter's taps (reference/kernel_fit.h)
// on a training environment, written as the table the kernel method reads.
#pragma once
#include <filesystem>
#include <string>

#include "reference/kernel_fit.h"

namespace prism {

struct FitKernelOptions {
  std::filesystem::path env, out;  // out empty: io/paths.h's default table
  uint32_t taps = 32, trainSize = 64, directions = 512, minLevels = 2, maxLevels = 11;
};

// Trains on the environment's cube reduced to trainSize and trainSize / 2 per face.
reference::KernelTable runFitKernel(FitKernelOptions& options);
std::string formatFitReport(const reference::KernelTable& table);

}  // namespace prism
