// prism bench, the scene part: speed against image error on the demo scenes. For each scene and
// setting (probe face size, Fresnel, local correction, cube or sphere map, dispersion, shadows, the
// update policy, the derived frame plan or everything on; for a scene with textures, the same
// scene factor-only) it reports the medians of every pass (fenced host clock, after a
// warm-up frame that pays pipeline compilation), the CPU frame time, the probe's memory, and the
// image error against the reference renderer at the same time: RMSE of the display values and SSIM
// over the image, RMSE on the hero's pixels (io/image_compare.h).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame/renderer.h"
#include "io/image_compare.h"

namespace prism {

struct SceneBenchOptions {
  bool quick = false;  // two scenes, fewer settings, 160x90: well under a minute
  std::string device;
  uint32_t runs = 5;   // timed frames per setting (median)
  std::vector<std::string> scenes;  // names in assets/scenes (empty: the four demo scenes, or `files`)
  // Scene files to measure instead: JSON scenes or glTF files (lit by `env`, default the studio HDR).
  std::vector<std::filesystem::path> files;
  std::filesystem::path env;
};

struct SceneBenchRow {
  std::string scene, setting;
  uint32_t probeSize = 0, width = 0, height = 0;
  ShadingOptions shading;
  bool everything = false;
  std::vector<PassTiming> passes;  // medians over the timed frames
  // Means per frame over the timed frames (amortized: a time-sliced or on-change probe does not
  // run everything every frame); shadeMs is the shading pass's median.
  double probeUpdateMs = 0.0;      // probe render + mips + prefilter + SH (+ sphere map)
  double shadeMs = 0.0;
  double frameMs = 0.0;            // all passes
  double cpuFrameMs = 0.0;
  double probeMiB = 0.0;           // radiance cube (RGBA32F) + prefiltered cube (RGBA16F), all levels
  double textureMiB = 0.0;         // the materials' textures on the device, all mips
  bool factorOnly = false;         // the scene's textures and vertex colours left out (their cost)
  // Against the reference renderer: display-referred (tone-mapped, sRGB-encoded, 0..1) over the
  // image and on the hero's pixels; the image's linear-radiance error too.
  ImageError image, hero, imageLinear;
  double referenceMs = 0.0;
  // The reference's own noise: the standard error of its display image (and on the hero's pixels),
  // the mean of two independent runs, half the display RMSE between them. An error figure above
  // is only resolved down to about this.
  double referenceNoise = 0.0, heroReferenceNoise = 0.0;
};

std::vector<SceneBenchRow> runSceneBench(const SceneBenchOptions& options);
std::string formatSceneBench(const std::vector<SceneBenchRow>& rows);
// scene_bench.csv and .json in `dir`.
void writeSceneBench(const std::filesystem::path& dir, const std::vector<SceneBenchRow>& rows);

}  // namespace prism
