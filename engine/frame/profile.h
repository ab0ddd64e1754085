// Per-frame, per-pass timings in the Chrome trace-event format (JSON; opens in Perfetto and
// chrome://tracing). Each pass is a complete event ("ph": "X") on the thread of its clock, each
// frame one on the host thread; every event's args say which clock it came from.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame/renderer.h"

namespace prism {

std::string traceJson(const std::vector<FrameTiming>& frames, const std::string& device);
// Atomic: a temporary file in the same directory, renamed when complete.
void writeTrace(const std::filesystem::path& path, const std::vector<FrameTiming>& frames, const std::string& device);

}  // namespace prism
