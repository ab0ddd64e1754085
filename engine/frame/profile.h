// Per-frame, per-pass timings in the Chrome trace-event format (JSON; opens in Perfetto and
// chrome://tracing). Each pass is a complete event ("ph": "X") on the thread of its clock, each
// frame one on the host thread; every event's args say which clock it came from.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame/renderer.h"

namespace prism {

// Each pass's median time over frames[first..] (ms and gpuMs), counting only the frames it ran in
// (`runs`: how many), in the first frame's pass order.
std::vector<PassTiming> medianPasses(const std::vector<FrameTiming>& frames, size_t first);

std::string traceJson(const std::vector<FrameTiming>& frames, const std::string& device);
// Atomic: a temporary file in the same directory, renamed when complete.
void writeTrace(const std::filesystem::path& path, const std::vector<FrameTiming>& frames, const std::string& device);

}  // namespace prism
