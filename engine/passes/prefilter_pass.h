// The prefiltered cube for image-based lighting: level l holds the GGX lobe of roughness
// levelRoughness(l) around R (N = V = R, split sum), level 0 the mirror level (one fetch per
// texel, no filtering). One pass over (face, level): one dispatch per level, z = face. Levels above
// the mirror read the source, or, given a BrightSplit, its residual plus its list integrated
// exactly. The irradiance (IrradiancePass) and the BRDF table (BrdfTable) are passes of their own.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "base/host_image.h"
#include "passes/bright_split_pass.h"
#include "passes/cube_moments.h"
#include "passes/loop_budget.h"
#include "cube_map.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

// Importance: GGX importance sampling with per-sample LOD (with or without the bright split);
// Kernel: fixed fitted taps; Quadrature: hierarchical quadrature over the source's mips with their
// luminance moments (CubeMoments), deterministic, for any source (a sun, soft boxes) at a cost that
// grows with the output's texels and the log of the source's.
enum class PrefilterMethod { Importance, Kernel, Quadrature };
const char* methodName(PrefilterMethod m);
PrefilterMethod parseMethod(const std::string& name);  // "importance" | "kernel" | "quadrature"; throws naming the value

struct PrefilterSettings {
  uint32_t size = 128;    // face size of the prefiltered cube (and its level 0)
  uint32_t levels = 0;    // 0: the whole chain, mipCount(size)
  PrefilterMethod method = PrefilterMethod::Importance;
  uint32_t samples = 48;  // importance samples per texel at level 1
  // Level l uses samples * growth^(l-1) (at most 65536): each level has a quarter of the texels of
  // the one above, so growth 4 keeps the cost per level constant and 1 gives every level the same
  // count. Rough levels need more: their lobes pick up small bright sources through few samples.
  float sampleGrowth = 2.0f;
  std::filesystem::path kernelTable;  // fixed-kernel taps; empty: io/paths.h's default
  // Levels that will be computed (empty: all). The others are made sampleable once, with
  // undefined contents, and must never be sampled: the frame plan leaves them out.
  std::vector<bool> computedLevels;
  // Where the texels' directions lie: Vulkan's texel centres (PRISM_GRID_CENTRES, for sampling),
  // or OpenEXR's cube pixel positions (PRISM_GRID_EDGES, for a file: bake, --dump-probe), whose
  // edge pixels lie on the cube's edges, so that the file holds each pixel's own integral.
  uint32_t grid = PRISM_GRID_CENTRES;
  // Quadrature: a cell is used whole where its angular radius is at most kappa x its distance from
  // the lobe's centre (or x the lobe's width, nearer), farKappa x beyond three widths (the tail,
  // smooth); smaller is more accurate and slower. Levels with alpha < 0.05, whose lobes leave
  // little weight beyond a few texels, use the sharp pair (measured: docs/BENCHMARKS.md).
  float kappa = 0.3f, farKappa = 0.6f;
  float sharpKappa = 0.8f, sharpFarKappa = 0.9f;
  // Level 1's own importance sample count (0: the rule above, `samples`; the frame's default is 24,
  // RenderSettings). Levels 2 and on keep samples * growth^(l-1).
  uint32_t firstLevelSamples = 0;
  // Importance sampling where a lane filters a texel: each level's samples made once into a table
  // (PrefilterPass::sampleTable) that every lane reads at the same place; false: every lane makes
  // each sample as it takes it (for comparison: the same samples, to float rounding).
  bool sampleTables = true;
  // Where a subgroup is full and of the device's usual size (Context::subgroupSize), its lanes go
  // through the bright list in runs of that constant length (prefilter.comp, kSubgroupLanes);
  // false: runs of a length found at run time (for comparison: the same terms in the same order).
  bool subgroupRuns = true;
};

// Perceptual roughness of level `level` out of `levels`: level / (levels - 1) (0 for one level).
float levelRoughness(uint32_t level, uint32_t levels);

// Faces first .. first + count - 1 of a cube (its layers).
struct FaceRange {
  uint32_t first = 0, count = 6;
  bool whole() const { return first == 0 && count == 6; }
};

class PrefilterPass {
 public:
  PrefilterPass(const Context& ctx, CommandRunner& runner, const PrefilterSettings& settings);

  // Records levels firstLevel .. firstLevel + levelCount - 1 from `source` (a cube with its mips in
  // a shader-read state visible to compute; `sampler` filters it). With `split` (the source's
  // BrightSplit, recorded before), the levels above the mirror read its residual and integrate its
  // list; without, the source itself. Quadrature reads `moments` (the source's, recorded before)
  // and no split. Leaves the levels in kReadyState. `faces`: only those faces of the levels (a
  // slice of them; the others keep what they hold: levels recorded whole before, else
  // prism::Error).
  void recordLevels(VkCommandBuffer cmd, const Image& source, VkSampler sampler, uint32_t firstLevel, uint32_t levelCount,
                    const BrightSplit* split = nullptr, const CubeMoments* moments = nullptr, FaceRange faces = {});

  const Image& cube() const { return cube_; }
  VkSampler sampler() const { return sampler_; }
  uint32_t levels() const { return cube_.desc.mipLevels; }
  const PrefilterSettings& settings() const { return settings_; }
  bool computes(uint32_t level) const { return settings_.computedLevels.empty() || settings_.computedLevels.at(level); }
  std::vector<float> roughnessPerLevel() const;
  uint32_t samplesAtLevel(uint32_t level) const;  // importance samples per texel at `level`
  // Importance, a lane per texel: the length of `level`'s sample table (its samples above the
  // horizon, made once: prefilter.comp's tableSum), 0 where the level makes its samples as it
  // takes them (a group per texel, another method, a table over the device's uniform range).
  uint32_t tableSamplesAtLevel(uint32_t level) const { return tableSamples_.at(level); }
  // The table of `level` for a source of `sourceSize` per face and `sourceLevels` mips at LOD bias
  // `bias`: per sample above the horizon (in the order taken), its direction in the frame around R
  // (z: n.l) and its LOD, as prefilter.comp's importanceSum makes them.
  std::vector<glm::vec4> sampleTable(uint32_t level, uint32_t sourceSize, uint32_t sourceLevels, float bias) const;
  float kappaAtLevel(uint32_t level) const;       // quadrature's kappa at `level`
  float farKappaAtLevel(uint32_t level) const;    // and beyond three lobe widths
  // Quadrature: the side of the block of texels a lane filters at `level` (1, 2 or 4; prefilter.comp's kBlock).
  uint32_t quadratureBlock(uint32_t level) const;
  // Quadrature: the finest mip of a source of `sourceSize` whose cells any computed level reads
  // (CubeMoments' firstMip; a finer one is never reached).
  uint32_t quadratureFinestMip(uint32_t sourceSize) const;
  // Where the split writes the mirror level (BrightSplitPass::record).
  MirrorTarget mirrorTarget() const { return {&cube_, kReadyState}; }
  // Every level, read back (after its last recording has finished).
  CubeMips read(CommandRunner& runner) const;
  // The invocations, over every level recorded so far, whose loops ran out of the device's loop
  // budget (shaders/loop_budget.glsl: lavapipe ends an invocation's loops after 65 535 iterations
  // in all), leaving their texels wrong: the quadrature's walk at a small kappa can. 0 where none.
  uint32_t invocationsOutOfBudget(CommandRunner& runner) const;

  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  // Per-sample LOD bias of importance sampling (levels): Krivanek & Colbert's 1 on the source
  // itself, 0.25 on the bright split's residual, which is smooth (measured: docs/BENCHMARKS.md).
  static constexpr float kLodBias = 1.0f, kSplitLodBias = 0.25f;

 private:
  const Context& ctx_;
  PrefilterSettings settings_;
  Image cube_;
  UniqueSampler sampler_;
  Buffer taps_;
  std::vector<std::pair<uint32_t, uint32_t>> levelTaps_;  // (first tap, count) per level
  Buffer emptyList_;  // bound in place of a bright list when there is none (a header of zeros)
  Program mirrorProgram_, program_;  // level 0's, and the method's (a specialization each)
  std::vector<Program> blockPrograms_;  // quadrature: blocks of 2 x 2 and 4 x 4 texels a lane
  std::vector<double> inverseLobeWeight_;  // 1 / ggxLobeWeightIntegral per level (0 at level 0)
  // Importance sampling: a group per texel at `level` (few texels, enough samples to split; the
  // bound is lower where the level has a table).
  bool perGroup(uint32_t level) const;
  bool tableFits(uint32_t level) const;  // tables on, importance, and the level's samples within maxUniformBufferRange
  std::vector<uint32_t> tableSamples_;          // per level (tableSamplesAtLevel)
  std::vector<bool> recordedWhole_;             // per level: recorded with all its faces (a slice may follow)
  // The method's program (importance and kernel) for a sample table of this length (0: none),
  // with or without the bright list's spread.
  Program methodProgram(uint32_t tableSamples, bool spread) const;
  std::map<uint32_t, Program> tablePrograms_;   // by table length
  // The same (by table length; 0: program_'s) for a list of blocks with their spread (kBrightSpread),
  // made at the first split that lists blocks.
  std::map<uint32_t, Program> spreadPrograms_;
  LoopBudgetCount budget_;  // over every level recorded (never reset: the pass's whole life)
  Buffer emptyTable_;                            // bound where a level reads no table
  std::map<std::tuple<uint32_t, uint32_t, uint32_t, float>, Buffer> tables_;  // by (level, source size, source mips, bias)
};

}  // namespace prism
