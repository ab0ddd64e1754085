// prism bench, the object part: what the frame costs as the scene grows. Scenes of 1, 8, 32 and 128
// objects (a glass hero at the centre, the others random spheres and boxes around it, a fixed seed;
// objectScene writes them as scene files), a 128² probe at 640×360: the probe render and the
// shading pass, medians over timed frames (fenced host clock, after a warm-up frame), the scenes
// taking turns frame by frame; and both with
// the rays walking the objects (the top level or the loop a shape: RenderSettings::probeTiles and
// ShadingOptions::shadowGrids off), and the shading pass with every sphere tessellated
// (sphereSilhouettes off), frame by frame in turn, for comparison.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism {

struct ObjectBenchOptions {
  std::string device;
  uint32_t runs = 5;
  bool quick = false;  // 1, 8 and 32 objects at 320×180
  std::filesystem::path outDir;  // where the scene files go (empty: a temporary directory)
};

struct ObjectBenchRow {
  uint32_t objects = 0, width = 0, height = 0, probeSize = 0;
  double probeRenderMs = 0.0, shadeMs = 0.0, frameMs = 0.0;
  double probeRenderWalkMs = 0.0, shadeWalkMs = 0.0;  // the rays walking the top level or the loop a shape
  // The figures above draw the sky every frame (a moving camera's cost); this is the shading pass
  // of the default renderer, whose still camera's sky is copied in (ShadingOptions::keepStillSky).
  double shadeSkyKeptMs = 0.0;
  // The probe render's and the shading pass's time over the 8-object scene's in the same round of
  // frames, the median over the rounds (0 without an 8-object scene).
  double renderPerEight = 0.0, shadePerEight = 0.0;
  // The shading pass with every sphere drawn as a tessellation (ShadingOptions::sphereSilhouettes
  // off), and how many spheres the default drew as their outline's octagon.
  double shadeTessellatedMs = 0.0;
  uint32_t outlines = 0;
};

// The scene of `objects` objects (the hero included) as a scene file's JSON, lit by `env`.
std::string objectScene(uint32_t objects, const std::filesystem::path& env);

std::vector<ObjectBenchRow> runObjectBench(const ObjectBenchOptions& options);
std::string formatObjectBench(const std::vector<ObjectBenchRow>& rows);
// object_bench.csv and .json in `dir`.
void writeObjectBench(const std::filesystem::path& dir, const std::vector<ObjectBenchRow>& rows);

}  // namespace prism
