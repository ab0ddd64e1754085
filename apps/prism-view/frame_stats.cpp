#include "frame_stats.h"

#include <cstdio>

namespace prism::view {

FrameStats::Entry& FrameStats::entry(const std::string& name) {
  for (Entry& e : passes_)
    if (e.name == name) return e;
  return passes_.emplace_back(Entry{name});
}

void FrameStats::add(const FrameTiming& timing, double frameMs) {
  for (const PassTiming& p : timing.passes) {
    const bool level = p.name.rfind("prefilter ", 0) == 0;  // "prefilter 3"
    Entry& e = entry(level ? "prefilter" : p.name);
    if (p.skipped) continue;
    e.totalMs += p.ms;
    ++e.runs;
  }
  frameMs_ += frameMs;
  ++frames_;
}

std::string FrameStats::summary() const {
  if (frames_ == 0) return "";
  char text[96];
  const double frame = frameMs_ / frames_;
  std::snprintf(text, sizeof text, "%.1f fps, frame %.1f ms |", frame > 0.0 ? 1000.0 / frame : 0.0, frame);
  std::string out = text;
  bool first = true;
  for (const Entry& e : passes_) {
    if (e.runs == 0) continue;
    std::snprintf(text, sizeof text, "%s %s %.1f", first ? "" : ",", e.name.c_str(), e.totalMs / frames_);
    out += text;
    first = false;
  }
  return out + " ms";
}

}  // namespace prism::view
