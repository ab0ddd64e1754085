#include "frame/profile.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/stats.h"

namespace prism {

std::vector<PassTiming> medianPasses(const std::vector<FrameTiming>& frames, size_t first) {
  std::vector<PassTiming> out;
  if (frames.empty()) return out;
  for (size_t p = 0; p < frames[0].passes.size(); ++p) {
    std::vector<double> ms, gpu;
    for (size_t f = first; f < frames.size(); ++f) {
      if (frames[f].passes[p].skipped) continue;
      ms.push_back(frames[f].passes[p].ms);
      gpu.push_back(frames[f].passes[p].gpuMs);
    }
    PassTiming t{frames[0].passes[p].name, median(ms), median(gpu)};
    t.runs = uint32_t(ms.size());
    out.push_back(t);
  }
  return out;
}

std::string traceJson(const std::vector<FrameTiming>& frames, const std::string& device) {
  using json = nlohmann::ordered_json;
  json events = json::array();
  enum { kHost = 1, kPasses = 2 };
  auto threadName = [&](int tid, const std::string& name) {
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", tid}, {"args", {{"name", name}}}});
  };
  if (frames.empty()) return json{{"traceEvents", events}}.dump();
  const TimingClock clock = frames[0].clock;
  const double hostZero = frames[0].cpuStartMs;
  threadName(kHost, "host: frames (steady clock)");
  threadName(kPasses, std::string("passes: ") + clockName(clock));
  // Microseconds from the first frame's start on the host clock. The fenced clock is that clock;
  // GPU timestamps have their own origin, so each frame's passes start at the frame's host start.
  const bool timestamps = clock == TimingClock::Timestamps;
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameTiming& f = frames[i];
    events.push_back({{"name", "frame " + std::to_string(i)}, {"cat", "frame"}, {"ph", "X"}, {"pid", 1}, {"tid", kHost},
                      {"ts", (f.cpuStartMs - hostZero) * 1000.0}, {"dur", f.cpuFrameMs * 1000.0},
                      {"args", {{"clock", "host steady clock"}}}});
    double frameGpuZero = 0.0;
    bool first = true;
    for (const auto& p : f.passes)
      if (!p.skipped && (first || p.startMs < frameGpuZero)) frameGpuZero = p.startMs, first = false;
    for (const auto& p : f.passes) {
      if (p.skipped) continue;
      double ts = timestamps ? (f.cpuStartMs - hostZero) + (p.startMs - frameGpuZero) : p.startMs - hostZero;
      events.push_back({{"name", p.name}, {"cat", "pass"}, {"ph", "X"}, {"pid", 1}, {"tid", kPasses}, {"ts", ts * 1000.0},
                        {"dur", p.ms * 1000.0},
                        {"args", {{"clock", clockName(clock)}, {"frame", i}, {"timestamp_ms", p.gpuMs}}}});
    }
  }
  json trace = {{"traceEvents", events},
                {"displayTimeUnit", "ms"},
                {"otherData", {{"device", device}, {"clock", clockName(clock)}, {"frames", frames.size()}}}};
  return trace.dump(1);
}

void writeTrace(const std::filesystem::path& path, const std::vector<FrameTiming>& frames, const std::string& device) {
  writeTextAtomically(path, "the profile", traceJson(frames, device) + "\n");
}

}  // namespace prism
