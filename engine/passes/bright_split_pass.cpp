#include "passes/bright_split_pass.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

uint32_t autoBrightTexels(uint32_t sourceSize, uint32_t block) {
  const uint64_t m = sourceSize / std::max(block, 1u);
  return uint32_t(std::clamp<uint64_t>(m * m / 128, 128, PRISM_BRIGHT_CAPACITY));
}

uint32_t brightTexelsFor(uint32_t texels, uint32_t sourceSize, uint32_t block) {
  return texels == kBrightAuto ? autoBrightTexels(sourceSize, block) : texels;
}

uint32_t brightBlockFor(uint32_t block, uint32_t sourceSize) {
  uint32_t b = block != kBrightBlockAuto ? block : std::clamp(sourceSize / 128, 1u, 4u);
  if (b == 3) b = 2;
  while (b > 1 && sourceSize % b != 0) b /= 2;
  return b;
}

BrightSplitPass::BrightSplitPass(const Context& ctx, uint32_t texels, uint32_t block)
    : ctx_(ctx),
      texels_(texels),
      block_(block),
      program_(createComputeProgram(ctx, loadShader(ctx, "bright_split.comp"), sizeof(gpu::BrightPush), {PRISM_BRIGHT_GROUP, 1, 1})),
      list_(createBuffer(ctx, sizeof(gpu::BrightHeader) + PRISM_BRIGHT_CAPACITY * sizeof(gpu::GpuBright),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Device)),
      residualMips_(ctx),
      sampler_(createSampler(ctx, {})) {
  if (texels == 0 || (texels > PRISM_BRIGHT_CAPACITY && texels != kBrightAuto))
    throw Error("bright split: " + std::to_string(texels) + " texels is outside 1.." + std::to_string(PRISM_BRIGHT_CAPACITY));
  if (block != kBrightBlockAuto && block != 1 && block != 2 && block != 4)
    throw Error("bright split: blocks of " + std::to_string(block) + " texels a side (known: 1, 2, 4, auto)");
  ImageDesc sd;
  sd.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  sd.width = sd.height = 1;
  sd.cube = true;
  sd.usage = VK_IMAGE_USAGE_STORAGE_BIT;
  mirrorStandIn_ = createImage(ctx, sd);
}

uint32_t BrightSplitPass::groups(uint32_t sourceSize) {
  return groupCount(6 * sourceSize * sourceSize, PRISM_BRIGHT_GROUP * PRISM_BRIGHT_TEXELS_PER_LANE);
}

void BrightSplitPass::record(VkCommandBuffer cmd, const Image& source, const MirrorTarget* mirror) {
  const uint32_t sourceSize = source.desc.width;
  constexpr ImageState kShaderWrite = state::computeWrite;
  constexpr VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  constexpr VkAccessFlags2 read = VK_ACCESS_2_SHADER_STORAGE_READ_BIT, write = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  if (mirror && mirror->cube->desc.width != sourceSize)
    throw Error("BrightSplitPass: the mirror level must have the source's face size");
  if (source.desc.mipLevels == 0 || std::max(1u, sourceSize >> (source.desc.mipLevels - 1)) != 1)
    throw Error("BrightSplitPass: the source needs its mips down to 1 x 1 a face (the mean radiance is read there)");
  if (!residual_.image) {
    ImageDesc d;
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    d.width = d.height = sourceSize;
    d.mipLevels = mipCount(sourceSize);
    d.cube = true;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // (tests read it back)
    residual_ = createImage(ctx_, d);
    counts_ = createBuffer(ctx_, (groups(sourceSize) * PRISM_BRIGHT_LEVELS + groups(sourceSize)) * sizeof(uint32_t),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
    // The stand-in is bound for the mirror binding when the split does not write it (a storage
    // image in GENERAL that is never written).
    pipelineBarrier(cmd, {}, {imageBarrier(mirrorStandIn_.image, state::undefined, kShaderWrite)});
  } else if (residual_.desc.width != sourceSize) {
    throw Error("BrightSplitPass: the source's face size changed from " + std::to_string(residual_.desc.width) + " to " +
                std::to_string(sourceSize) + " (one pass splits one source size)");
  }
  const uint32_t groupCount = groups(sourceSize);
  // Last time's reads of the residual, of the list and counts (compute) and of the mirror level
  // (its readers) finish before they are rewritten.
  const ImageState discard{kResidualReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  const VkBufferMemoryBarrier2 list = bufferBarrier(list_.buffer, cs, VK_ACCESS_2_NONE, cs, write),
                               counts = bufferBarrier(counts_.buffer, cs, VK_ACCESS_2_NONE, cs, write);
  if (mirror) {
    const ImageState mirrorDiscard{mirror->ready.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
    pipelineBarrier(cmd, {list, counts},
                    {imageBarrier(residual_.image, discard, kShaderWrite), imageBarrier(mirror->cube->image, mirrorDiscard, kShaderWrite, {0, 1})});
  } else {
    pipelineBarrier(cmd, {list, counts}, {imageBarrier(residual_.image, discard, kShaderWrite)});
  }
  bindProgram(ctx_, cmd, program_,
              {Bind::sampled(PRISM_BIND_SOURCE, source.mipViews.at(0), sampler_),
               Bind::sampled(PRISM_BIND_SOURCE_VIEW, source.mipViews.at(source.desc.mipLevels - 1), sampler_),
               Bind::storage(PRISM_BIND_TARGET, residual_.mipViews[0]), Bind::buf(PRISM_BIND_BRIGHT, list_.buffer),
               Bind::storage(PRISM_BIND_MIRROR, mirror ? mirror->cube->mipViews[0].get() : mirrorStandIn_.mipViews[0].get()),
               Bind::buf(PRISM_BIND_BRIGHT_COUNTS, counts_.buffer)});
  const uint32_t block = brightBlockFor(block_, sourceSize);
  gpu::BrightPush push{sourceSize, brightTexelsFor(texels_, sourceSize, block), source.desc.mipLevels, mirror ? 1u : 0u,
                       PRISM_BRIGHT_COUNT, groupCount, block};
  // Count per group, select (one group), write per group; each phase reads what the one before wrote.
  pushConstants(cmd, program_, push);
  vkCmdDispatch(cmd, groupCount, 1, 1);
  pipelineBarrier(cmd, {bufferBarrier(counts_.buffer, cs, write, cs, read | write)}, {});
  push.phase = PRISM_BRIGHT_SELECT;
  pushConstants(cmd, program_, push);
  vkCmdDispatch(cmd, 1, 1, 1);
  pipelineBarrier(cmd, {bufferBarrier(counts_.buffer, cs, write, cs, read), bufferBarrier(list_.buffer, cs, write, cs, read | write)}, {});
  push.phase = PRISM_BRIGHT_WRITE;
  pushConstants(cmd, program_, push);
  vkCmdDispatch(cmd, groupCount, 1, 1);
  const VkBufferMemoryBarrier2 listReady = bufferBarrier(list_.buffer, cs, write, cs, read);
  if (mirror) pipelineBarrier(cmd, {listReady}, {imageBarrier(mirror->cube->image, kShaderWrite, mirror->ready, {0, 1})});
  else pipelineBarrier(cmd, {listReady}, {});
  residualMips_.record(cmd, residual_, kResidualReadyState);
  recorded_ = true;
}

BrightSplit BrightSplitPass::output() const {
  if (!recorded_) throw Error("BrightSplitPass: no split has been recorded yet");
  return {list_.buffer, &residual_, brightBlockFor(block_, residual_.desc.width)};
}

gpu::BrightHeader BrightSplitPass::readHeader(CommandRunner& runner) const {
  output();  // a split must have run
  const std::vector<std::byte> bytes = readbackBuffer(ctx_, runner, list_.buffer, sizeof(gpu::BrightHeader),
                                                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  gpu::BrightHeader h;
  std::memcpy(&h, bytes.data(), sizeof h);
  return h;
}

std::vector<gpu::GpuBright> BrightSplitPass::readEntries(CommandRunner& runner) const {
  const uint32_t n = std::min(readHeader(runner).info.x, uint32_t(PRISM_BRIGHT_CAPACITY));
  std::vector<gpu::GpuBright> entries(n);
  if (n == 0) return entries;
  const std::vector<std::byte> bytes =
      readbackBuffer(ctx_, runner, list_.buffer, sizeof(gpu::BrightHeader) + n * sizeof(gpu::GpuBright),
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  std::memcpy(entries.data(), bytes.data() + sizeof(gpu::BrightHeader), n * sizeof(gpu::GpuBright));
  return entries;
}

}  // namespace prism
