#include "passes/tonemap_pass.h"

#include "shared.h"
#include "vk/barriers.h"

namespace prism {

TonemapPass::TonemapPass(const Context& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx),
      program_(createComputeProgram(ctx, loadShader(ctx, "tonemap.comp"), sizeof(gpu::TonemapPush),
                                    {PRISM_TONEMAP_GROUP, PRISM_TONEMAP_GROUP, 1})) {
  ImageDesc d;
  d.format = VK_FORMAT_R8G8B8A8_UNORM;
  d.width = width;
  d.height = height;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ldr_ = createImage(ctx, d);
}

void TonemapPass::record(VkCommandBuffer cmd, VkImageView hdrView, float exposure) {
  // The previous frame's output (written here, maybe copied out) is discarded.
  ImageState before{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                    VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(ldr_.image, before, state::computeWrite)});
  bindProgram(ctx_, cmd, program_, {Bind::storage(PRISM_BIND_SOURCE, hdrView), Bind::storage(PRISM_BIND_TARGET, ldr_.view)});
  uint32_t w = ldr_.desc.width, h = ldr_.desc.height;
  pushConstants(cmd, program_, gpu::TonemapPush{w, h, exposure});
  vkCmdDispatch(cmd, groupCount(w, PRISM_TONEMAP_GROUP), groupCount(h, PRISM_TONEMAP_GROUP), 1);
}

}  // namespace prism
