// Prefiltering of a radiance cube (with its box mip chain) for image-based lighting:
//  - the prefiltered cube: level l holds the GGX lobe of roughness levelRoughness(l) around R
//    (N = V = R), level 0 is the mirror level (one fetch per texel, no filtering);
//  - irradiance as 9 RGB SH coefficients;
//  - the split-sum BRDF table, computed once at construction.
// One pass over (face, level): one dispatch per level, z = face.
#pragma once
#include <filesystem>
#include <vector>
#include <string>
#include <vector>

#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "passes/mip_chain.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

enum class PrefilterMethod { Importance, Kernel };
const char* methodName(PrefilterMethod m);
PrefilterMethod parseMethod(const std::string& name);  // "importance" | "kernel"; throws naming the value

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
  // Bright/residual split (bright_split.comp): at most this many of the source's brightest texels
  // are integrated exactly by every level above the mirror and the samples see only the rest,
  // clamped to the threshold. 0: no split (samples see the source itself); kBrightAuto: scaled
  // with the source (autoBrightTexels). When on, recordSplit must run on each new source before
  // recordLevels.
  static constexpr uint32_t kBrightAuto = ~0u;
  uint32_t brightTexels = kBrightAuto;
};

// The bright split's texels for a source of `sourceSize` per face when asked for kBrightAuto:
// size^2 / 128 (a bright area is a fixed share of the sphere, so its texels grow with the face's
// area), at least 128 and at most PRISM_BRIGHT_CAPACITY: 128 up to 128 per face, 512 at 256.
// Measured (prism bench at 64 -> 32 and 128 -> 128): the studio's soft boxes take about 110 texels
// at 128 per face; 64 texels left them in the residual (3.9 % worst level), 128 give 0.88 %.
uint32_t autoBrightTexels(uint32_t sourceSize);
// `texels` (PrefilterSettings::brightTexels) for a source of `sourceSize` per face.
uint32_t brightTexelsFor(uint32_t texels, uint32_t sourceSize);

// Perceptual roughness of level `level` out of `levels`: level / (levels - 1) (0 for one level).
float levelRoughness(uint32_t level, uint32_t levels);


class PrefilterPass {
 public:
  PrefilterPass(const Context& ctx, CommandRunner& runner, const PrefilterSettings& settings);

  // Splits `source` (a cube in a shader-read state visible to compute, level 0 of `sourceSize`)
  // into its brightest texels and the residual cube with its mips, which recordLevels then reads
  // for every level above the mirror. Needed whenever usesSplit() and the source changed; a no-op
  // otherwise.
  // When the source has the prefiltered cube's size, the split also writes the mirror level (level
  // 0, when computed) from the texels it reads anyway, and recordLevels skips it.
  void recordSplit(VkCommandBuffer cmd, const Image& source);
  // Workgroups of the split's count and write phases for a source of this face size.
  static uint32_t splitGroups(uint32_t sourceSize);
  // Whether the split is on and some level above the mirror is computed (it is what they read).
  bool usesSplit() const;
  // Whether recordSplit writes the mirror level for a source of this face size (then no pass of
  // its own computes level 0).
  bool splitWritesMirror(uint32_t sourceSize) const;
  // `source` is a cube with its mips in a shader-read state visible to compute, `sampler` the one
  // to filter it with. Leaves the levels in kReadyState.
  void recordLevels(VkCommandBuffer cmd, const Image& source, VkSampler sampler, uint32_t firstLevel, uint32_t levelCount);
  // Leaves the SH buffer readable by fragment shaders and the host.
  void recordIrradiance(VkCommandBuffer cmd, const Image& source, VkSampler sampler);

  const Image& cube() const { return cube_; }
  VkSampler sampler() const { return sampler_; }
  uint32_t levels() const { return cube_.desc.mipLevels; }
  const PrefilterSettings& settings() const { return settings_; }
  std::vector<float> roughnessPerLevel() const;
  uint32_t samplesAtLevel(uint32_t level) const;  // importance samples per texel at `level`
  VkBuffer shBuffer() const { return sh_.buffer; }
  gpu::GpuSH readIrradianceSH() const;  // host copy of the last computed coefficients (after a wait)
  const Image& brdfLut() const { return lut_; }
  // The last split's header (entry count, threshold, mean) and entries, read back (for tests and
  // tools: the list itself stays in device memory); the residual cube (kSourceReadyState), made
  // at the first split.
  gpu::BrightHeader readBrightHeader(CommandRunner& runner) const;
  std::vector<gpu::GpuBright> readBrightEntries(CommandRunner& runner) const;
  const Image& residual() const { return residual_; }
  VkSampler lutSampler() const { return lutSampler_; }

  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  static constexpr uint32_t kLutSize = 64;
  // Per-sample LOD bias of importance sampling (levels): Krivanek & Colbert's 1 on the source
  // itself, 0.25 on the bright split's residual, which is smooth. Measured (prism bench, 64 x 2 +
  // 64 bright texels, worst level): 1 gives 0.39 / 1.8 / 1.3 % on rooitou / studio / Kerner,
  // 0.5 0.2 / 1.0 / 0.7 %, 0.25 0.20 / 1.02 / 0.52 %, 0 0.2 / 1.1 / 0.4 %; without the split 1 is best.
  static constexpr float kLodBias = 1.0f, kSplitLodBias = 0.25f;
  static constexpr ImageState kSourceReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  PrefilterSettings settings_;
  Image cube_;
  UniqueSampler sampler_;
  Buffer sh_;
  Buffer taps_;
  std::vector<std::pair<uint32_t, uint32_t>> levelTaps_;  // (first tap, count) per level
  Image lut_;
  UniqueSampler lutSampler_;
  Program prefilter_, project_;
  // The split: its program, the list, the residual cube (made at the first split's source size).
  Program split_;
  Buffer bright_;
  Buffer splitCounts_;  // per group and candidate, then each group's first entry (made at the first split)
  Image residual_;
  MipChain residualMips_;
  bool splitRecorded_ = false;  // the levels above the mirror (and the mirror, see splitWritesMirror) come from the last split
  Image mirrorStandIn_;         // bound in place of level 0 when the split does not write it
  std::vector<double> inverseLobeWeight_;  // 1 / ggxLobeWeightIntegral per level (0 at level 0)
};

}  // namespace prism
