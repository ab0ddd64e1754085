// The bright/residual split of a prefilter source (bright_split.comp): the source's brightest
// texels go to a list that every level above the mirror integrates exactly, the rest, clamped to
// the threshold, to a residual cube with its mips that the samples read. A 69 000 sun is then no
// longer noise in a few importance samples (docs/BENCHMARKS.md has the measurements).
#pragma once
#include <cstdint>
#include <vector>

#include "passes/mip_chain.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

// A bright-texel count meaning "scaled with the source" (autoBrightTexels).
inline constexpr uint32_t kBrightAuto = ~0u;

// The entries for a source of `sourceSize` per face listed in blocks of `block` x `block` texels
// when asked for kBrightAuto: m^2 / 128 for m = sourceSize / block, the list's own face size (a
// bright area is a fixed share of the sphere, so its entries grow with that face's area), at least
// 128 and at most PRISM_BRIGHT_CAPACITY: 128 up to 128 per face, 512 at 256 in single texels, 128
// at 256 in blocks of 2. Why this rule: docs/BENCHMARKS.md.
uint32_t autoBrightTexels(uint32_t sourceSize, uint32_t block = 1);
// `texels` (a count, or kBrightAuto) for a source of `sourceSize` per face, in blocks of `block`.
uint32_t brightTexelsFor(uint32_t texels, uint32_t sourceSize, uint32_t block = 1);

// A block size meaning "from the source's size" (brightBlockFor).
inline constexpr uint32_t kBrightBlockAuto = 0;
// The block side for `block` (1, 2, 4, or kBrightBlockAuto) and a source of `sourceSize`: auto
// lists the source at 128 texels a face side at most, blocks of 2 at 256 and 4 at 512 and above
// (the list's entries, and so every filtered texel's cost, then stay those of a 128^2 source);
// a block that does not divide the face is halved until it does.
uint32_t brightBlockFor(uint32_t block, uint32_t sourceSize);

// What the split hands to PrefilterPass::recordLevels: the list and the residual cube.
struct BrightSplit {
  VkBuffer list = VK_NULL_HANDLE;  // BrightHeader, then GpuBright entries
  const Image* residual = nullptr;  // in BrightSplitPass::kResidualReadyState, all mips
  uint32_t block = 1;  // the entries' block side: above 1 they carry their spread
};

// Where the split also writes the prefiltered mirror level, from the texels it reads anyway: level
// 0 of an rgba16f cube with the source's face size, in `ready` before and after.
struct MirrorTarget {
  const Image* cube = nullptr;
  ImageState ready{};
};

class BrightSplitPass {
 public:
  // `texels`: at most this many entries (1..PRISM_BRIGHT_CAPACITY, or kBrightAuto); `block`: an
  // entry's texels a side (1, 2, 4, or kBrightBlockAuto: brightBlockFor).
  BrightSplitPass(const Context& ctx, uint32_t texels, uint32_t block = 1);

  // `source`: a cube with its mips in a shader-read state visible to compute. Rewrites the list
  // and the residual (made at the first call: one pass splits one source size) and, when `mirror`
  // is given, level 0 of its cube.
  void record(VkCommandBuffer cmd, const Image& source, const MirrorTarget* mirror = nullptr);
  // The last split's outputs (record must have run).
  BrightSplit output() const;
  bool recorded() const { return recorded_; }

  uint32_t texels() const { return texels_; }
  // Workgroups of the count and write phases for a source of this face size.
  static uint32_t groups(uint32_t sourceSize);
  // The last split's header (entry count, threshold, mean) and entries, read back (for tests and
  // tools: the list itself stays in device memory); the residual cube.
  gpu::BrightHeader readHeader(CommandRunner& runner) const;
  std::vector<gpu::GpuBright> readEntries(CommandRunner& runner) const;
  const Image& residual() const { return residual_; }

  static constexpr ImageState kResidualReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  uint32_t texels_;
  uint32_t block_;  // as asked (kBrightBlockAuto: brightBlockFor the source's size)
  Program program_;
  Buffer list_;
  Buffer counts_;  // per group and candidate, then each group's first entry (made at the first split)
  Image residual_;
  MipChain residualMips_;
  UniqueSampler sampler_;
  Image mirrorStandIn_;  // bound in place of the mirror level when the split does not write it
  bool recorded_ = false;
};

}  // namespace prism
