#include "passes/sphere_map_pass.h"

#include <cmath>

#include "shared.h"

namespace prism {

uint32_t SphereMapPass::sizeFor(uint32_t cubeFaceSize) {
  return std::max(1u, uint32_t(std::lround(double(cubeFaceSize) * std::sqrt(6.0))));
}

SphereMapPass::SphereMapPass(const Context& ctx, CommandRunner& runner, uint32_t cubeFaceSize, uint32_t levels)
    : ctx_(ctx),
      sampler_(createSampler(ctx, {})),
      program_(createComputeProgram(ctx, loadShader(ctx, "sphere_map.comp"), sizeof(gpu::SpherePush),
                                    {PRISM_SPHERE_GROUP, PRISM_SPHERE_GROUP, 1})) {
  ImageDesc d;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.width = d.height = sizeFor(cubeFaceSize);
  d.mipLevels = std::min(levels, mipCount(d.width));
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
            VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  image_ = createImage(ctx, d);
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(image_.image, state::undefined, state::clearDst)});
  VkClearColorValue black{};
  VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, d.mipLevels, 0, 1};
  vkCmdClearColorImage(cmd, image_.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &all);
  pipelineBarrier(cmd, {}, {imageBarrier(image_.image, state::clearDst, kReadyState)});
  runner.submitAndWait();
}

void SphereMapPass::record(VkCommandBuffer cmd, std::span<const Bind> frame, VkImageView probe, VkSampler sampler) {
  // Last frame's map was read by the shading pass; all of it is rewritten.
  ImageState before{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(image_.image, before, state::computeWrite)});
  for (uint32_t level = 0; level < image_.desc.mipLevels; ++level) {
    uint32_t n = std::max(1u, image_.desc.width >> level);
    bindProgram(ctx_, cmd, program_,
                {Bind::sampled(PRISM_BIND_PROBE, probe, sampler), Bind::storage(PRISM_BIND_TARGET, image_.mipViews[level])},
                frame);
    pushConstants(cmd, program_, gpu::SpherePush{n, level});
    vkCmdDispatch(cmd, groupCount(n, PRISM_SPHERE_GROUP), groupCount(n, PRISM_SPHERE_GROUP), 1);
  }
  pipelineBarrier(cmd, {}, {imageBarrier(image_.image, state::computeWrite, kReadyState)});
}

}  // namespace prism
