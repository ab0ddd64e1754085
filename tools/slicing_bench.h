// prism bench, the slicing part: what a time-sliced probe saves and what it costs the image. The
// dynamic demo (or a given scene) rendered frame by frame at a fixed step with its probe updated
// every frame, time-sliced at 1, 2 and 3 faces a frame, and updated every frame with its sharp
// levels' faces filtered over 2, 3 and 6 frames (ProbeSettings::filterSlices), the same frames side by side: each
// frame's time (mean and worst: the frame that also filters the cube is the slow one) and probe
// work, and each frame's display image against the every-frame one (RMSE of the tone-mapped sRGB
// values, worst pixel), whose worst frame is held to kSlicingTolerance.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism {

// The display RMSE against updating the probe every frame that a time-sliced default may leave on
// any frame: one 8-bit step (1/255), the resolution of the written image.
constexpr double kSlicingTolerance = 1.0 / 255.0;

struct SlicingBenchOptions {
  std::string device;
  uint32_t runs = 5;   // (unused: every frame of the sequence is timed)
  bool quick = false;  // 320x180, 6 frames: every frame, 2 faces a frame and the sharp levels over 3 (else 1280x720, 24 frames, all)
  std::filesystem::path scene;  // empty: the dynamic demo
};

struct SlicingBenchRow {
  std::string setting;           // "every frame", "sliced K/frame" or "sharp levels /K"
  uint32_t facesPerFrame = 6;    // 6: every frame
  uint32_t filterSlices = 1;     // ProbeSettings::filterSlices (1: every level whole every frame)
  uint32_t frames = 0, width = 0, height = 0, probeSize = 0;
  uint32_t filterFrames = 0;     // frames that filtered the cube (a cycle's last)
  double meanFrameMs = 0.0, worstFrameMs = 0.0;  // every pass of a frame, summed (fenced clock)
  double meanProbeMs = 0.0, worstProbeMs = 0.0;  // the probe's passes only (render, mips, split or cells, levels, SH)
  double meanRmse = 0.0, worstRmse = 0.0;        // display RMSE against every frame's image, over the frames
  double worstPixel = 0.0;                       // the largest display difference in any channel of any frame
};

std::vector<SlicingBenchRow> runSlicingBench(const SlicingBenchOptions& options);
std::string formatSlicingBench(const std::vector<SlicingBenchRow>& rows);
// slicing_bench.csv and .json in `dir`.
void writeSlicingBench(const std::filesystem::path& dir, const std::vector<SlicingBenchRow>& rows);

}  // namespace prism
