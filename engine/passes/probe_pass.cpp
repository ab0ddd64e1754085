#include "passes/probe_pass.h"

#include "passes/scene_gpu.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/check.h"

namespace prism {

ProbePass::ProbePass(const Context& ctx, uint32_t faceSize, uint32_t levels, const TraceFeatures& features)
    : ctx_(ctx),
      render_(createComputeProgram(ctx,
                                   loadShader(ctx, sceneFitsUniformBlocks(ctx, features) ? "probe_render_uniform.comp"
                                                                                                      : "probe_render.comp"),
                                   sizeof(gpu::ProbePush),
                                   {PRISM_PROBE_GROUP, PRISM_PROBE_GROUP, 1}, features.constants())),
      mips_(ctx) {
  if (faceSize > ctx.limits().maxImageDimensionCube)
    throw Error("probe size " + std::to_string(faceSize) + " exceeds the device's maxImageDimensionCube (" +
                std::to_string(ctx.limits().maxImageDimensionCube) + ")");
  if (levels == 0 || levels > mipCount(faceSize))
    throw Error("probe level count " + std::to_string(levels) + " is out of range 1.." + std::to_string(mipCount(faceSize)));
  ImageDesc desc;
  desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;  // see probe_render.comp
  desc.width = desc.height = faceSize;
  desc.mipLevels = levels;
  desc.cube = true;
  desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  cube_ = createImage(ctx, desc);
  sampler_ = createSampler(ctx, {});
}

void ProbePass::recordRender(VkCommandBuffer cmd, std::span<const Bind> scene) {
  // The previous frame's fragment reads must finish before the rewrite; the old contents are
  // discarded (UNDEFINED), all levels are rewritten this frame.
  ImageState previous{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, previous, state::computeWrite)});
  bindProgram(ctx_, cmd, render_, {Bind::storage(PRISM_BIND_TARGET, cube_.mipViews[0])}, scene);
  uint32_t n = faceSize();
  pushConstants(cmd, render_, gpu::ProbePush{n, 0u, 6u});
  vkCmdDispatch(cmd, groupCount(n, PRISM_PROBE_GROUP), groupCount(n, PRISM_PROBE_GROUP), 6);
}

void ProbePass::recordSlice(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount,
                            bool complete) {
  if (firstFace + faceCount > 6 || faceCount == 0) throw Error("probe slice out of range");
  // Level 0 goes to the storage layout whole (its view is bound whole) and keeps its texels: the
  // other faces hold older slices of this cycle or the previous cycle's.
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, kReadyState, state::computeWrite, {0, 1})});
  bindProgram(ctx_, cmd, render_, {Bind::storage(PRISM_BIND_TARGET, cube_.mipViews[0])}, scene);
  uint32_t n = faceSize();
  pushConstants(cmd, render_, gpu::ProbePush{n, firstFace, faceCount});
  vkCmdDispatch(cmd, groupCount(n, PRISM_PROBE_GROUP), groupCount(n, PRISM_PROBE_GROUP), faceCount);
  if (!complete) {
    pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, state::computeWrite, kReadyState, {0, 1})});
    return;
  }
  // The cycle is complete: the other levels (rebuilt from level 0 by recordMips) are discarded.
  ImageState discard{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  if (levels() > 1) pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, discard, state::computeWrite, {1, levels() - 1})});
}

void ProbePass::recordMips(VkCommandBuffer cmd) { mips_.record(cmd, cube_, kReadyState); }

}  // namespace prism
