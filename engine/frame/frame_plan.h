// What a frame runs, decided once from the scene and the settings: which probe passes and which
// prefiltered levels the materials need, the probe's size, and which filter passes run.
#pragma once
#include <cstdint>
#include <vector>

#include "passes/bright_split_pass.h"
#include "passes/prefilter_pass.h"
#include "scene/scene.h"

namespace prism {

// Only the work the scene needs: which prefiltered levels some material samples (a roughness r
// reads lod r (levels - 1), i.e. the two levels around it; a roughness texture, every level up to
// its factor's), whether any material has a diffuse part (irradiance), whether anything samples the
// probe at all.
struct FramePlan {
  bool probe = true;
  std::vector<bool> levels;
  bool irradiance = true;
};
FramePlan framePlan(const Scene& scene, uint32_t levels);

// `probe.size: "auto"`: the smallest power of two (16..512, and the device limit) whose texels are
// no coarser than what the camera can resolve in any object's reflection at this image size (at
// time 0): a mirror of projected radius r pixels turns one pixel into about 2 / r radians of
// reflected direction, a GGX lobe of roughness a blurs over about a^2 / 2 radians anyway; a cube
// face of n texels spans pi / 2.
uint32_t autoProbeSize(const Scene& scene, uint32_t width, uint32_t height);

// Which filter passes run for a prefiltered cube and a source of `sourceSize` per face.
struct FilterPlan {
  // The bright split: it is on (brightTexels > 0) and some level above the mirror is computed
  // (they are what read it).
  bool split = false;
  // The split also writes the mirror level, from the texels it reads anyway: the source has the
  // cube's face size and level 0 is computed. No prefilter dispatch computes level 0 then.
  bool mirrorInSplit = false;
  // The source's luminance moments (CubeMoments): the quadrature method reads them, not a split.
  bool moments = false;
  uint32_t firstLevel() const { return mirrorInSplit ? 1 : 0; }
};
FilterPlan filterPlan(uint32_t brightTexels, const PrefilterPass& prefilter, uint32_t sourceSize);

// The whole filter into one command buffer (offline use: tests, tools): the split or the moments
// when planned (`split` or `moments`, of this source, must then be given), then every computed
// level from plan.firstLevel().
void recordFilter(VkCommandBuffer cmd, const FilterPlan& plan, BrightSplitPass* split, PrefilterPass& prefilter,
                  const Image& source, VkSampler sampler, const CubeMoments* moments = nullptr);

}  // namespace prism
