#include "passes/mip_chain.h"

#include "shared.h"

namespace prism {

MipChain::MipChain(const Context& ctx)
    : ctx_(ctx),
      program_(createComputeProgram(ctx, loadShader(ctx, "mip_downsample.comp"), sizeof(gpu::MipPush),
                                    {PRISM_MIP_GROUP, PRISM_MIP_GROUP, 1})) {}

void MipChain::record(VkCommandBuffer cmd, const Image& cube, ImageState after, uint32_t from) const {
  constexpr ImageState storageRead{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
                                   VK_IMAGE_LAYOUT_GENERAL};
  const uint32_t levels = cube.desc.mipLevels;
  for (uint32_t mip = from + 1; mip < levels; ++mip) {
    pipelineBarrier(cmd, {}, {imageBarrier(cube.image, state::computeWrite, storageRead, {mip - 1, 1})});
    bindProgram(ctx_, cmd, program_,
                {Bind::storage(PRISM_BIND_SOURCE, cube.mipViews[mip - 1]), Bind::storage(PRISM_BIND_TARGET, cube.mipViews[mip])});
    uint32_t n = std::max(1u, cube.desc.width >> mip);
    pushConstants(cmd, program_, gpu::MipPush{n, mip});
    vkCmdDispatch(cmd, groupCount(n, PRISM_MIP_GROUP), groupCount(n, PRISM_MIP_GROUP), 6);
  }
  // Every level was last written (and all but the last also read) by compute.
  ImageState written{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL};
  pipelineBarrier(cmd, {}, {imageBarrier(cube.image, written, after)});
}

}  // namespace prism
