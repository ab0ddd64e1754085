// Per-pass means over the frames since the last title update, formatted for the title bar. The
// prefilter's per-level passes are summed into one "prefilter" entry to keep the title short.
#pragma once
#include <string>
#include <vector>

#include "frame/renderer.h"

namespace prism::view {

class FrameStats {
 public:
  // `frameMs`: the whole loop iteration (events, render, present) on the host clock.
  void add(const FrameTiming& timing, double frameMs);
  uint32_t frames() const { return frames_; }
  std::string summary() const;  // "8.1 fps, frame 123.4 ms | probe render 23.5, ... ms"
  void reset() { *this = {}; }

 private:
  struct Entry {
    std::string name;
    double totalMs = 0.0;  // summed over the frames, skipped passes count 0
    uint32_t runs = 0;     // frames it ran in (never: left out of the title)
  };
  Entry& entry(const std::string& name);

  std::vector<Entry> passes_;  // in the order the renderer runs them
  double frameMs_ = 0.0;
  uint32_t frames_ = 0;
};

}  // namespace prism::view
