// prism bench, the floor part (issue 14, item 5): where the frame's time goes against what this
// device pays at least for each kind of work. Microbenchmarks over a cube's texels (floor.comp):
// the cost of a submit and of a dispatch, and per texel of a store, of a cube sample and of a ray
// against k spheres; the fragment floor is the shading pass of a scene with nothing in it (the
// sky: one cube sample a pixel). Then each pass of the dynamic demo's frame next to the floor of
// the same count of work. Fenced host clock, medians over runs after a warm-up.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vk/context.h"

namespace prism {

struct FloorBenchOptions {
  std::string device;
  uint32_t runs = 5;
  bool quick = false;  // the demo at 320x180, cubes of 64²
};

// One measured floor: `count` items (submits, dispatches, texels, rays) of `work` in `ms`.
struct FloorRow {
  std::string work;
  uint32_t size = 0;  // face size (0: not a cube)
  uint64_t count = 0;
  double ms = 0.0;
  double nsPerItem = 0.0;  // above the dispatch's own cost
};

// A pass of the demo's frame, and the floor of its count of work (`floor`: what it is made of).
struct PassFloorRow {
  std::string pass;
  double ms = 0.0;
  std::string floor;
  double floorMs = 0.0;
};

struct FloorBench {
  uint32_t width = 0, height = 0, probeSize = 0;
  std::vector<FloorRow> floors;
  std::vector<PassFloorRow> passes;
  // The demo's frame (its passes summed), by how the tone map runs: {how, ms}.
  std::vector<std::pair<std::string, double>> frames;
};

FloorBench runFloorBench(const FloorBenchOptions& options);
// The compute floors alone, on `ctx`, over a cube of faceSize² faces (rays against each of
// sphereCounts spheres): submit, dispatch, store, sample, rays, in that order.
std::vector<FloorRow> measureComputeFloors(const Context& ctx, uint32_t faceSize, uint32_t runs, const std::vector<uint32_t>& sphereCounts);
std::string formatFloorBench(const FloorBench& bench);
// floor_bench.csv (the floors, then the passes) and floor_bench.json in `dir`.
void writeFloorBench(const std::filesystem::path& dir, const FloorBench& bench);

}  // namespace prism
