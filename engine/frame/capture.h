// Headless capture: N frames at a fixed time step, per-pass timings, the last frame written out.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "frame/renderer.h"

namespace prism {

struct CaptureOptions {
  std::filesystem::path scene;
  std::filesystem::path out;  // .png (tone-mapped) or .exr (linear HDR)
  std::filesystem::path dumpProbe;
  std::filesystem::path profile;  // optional: per-frame, per-pass timings as a Chrome trace (.json)  // optional: the last frame's prefiltered probe as an OpenEXR cube
  uint32_t frames = 1;
  double timeStep = 1.0 / 60.0;  // frame i is rendered at time i * timeStep
  RenderSettings render;
  bool validate = false;  // validation + synchronization validation; any error fails the capture
  std::string device;
  std::optional<TimingClock> clock;
};

struct CaptureReport {
  std::string device;
  TimingClock clock = TimingClock::Timestamps;
  uint32_t frames = 0, timedFrames = 0;
  std::vector<PassTiming> medianPasses;  // median over the timed frames (the first is warm-up)
  double medianCpuFrameMs = 0.0;
  uint32_t validationErrors = 0;
};

// Throws prism::Error with a message for the user; writes nothing on failure.
CaptureReport runCapture(const CaptureOptions& options);
std::string formatReport(const CaptureReport& report);

// The default demo scene shipped in assets/ (absolute; PRISM_ASSET_DIR overrides the root).
std::filesystem::path defaultScenePath();

}  // namespace prism
