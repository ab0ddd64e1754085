#include "passes/brdf_table.h"

#include "shared.h"
#include "vk/pipeline.h"

namespace prism {

BrdfTable::BrdfTable(const Context& ctx, CommandRunner& runner) {
  ImageDesc d;
  d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  d.width = d.height = kSize;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  lut_ = createImage(ctx, d);
  sampler_ = createSampler(ctx, {VK_FILTER_LINEAR, VK_SAMPLER_MIPMAP_MODE_NEAREST});
  Program program = createComputeProgram(ctx, loadShader(ctx, "brdf_lut.comp"), sizeof(gpu::LutPush),
                                         {PRISM_LUT_GROUP, 1, 1});
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(lut_.image, state::undefined, state::computeWrite)});
  bindProgram(ctx, cmd, program, {Bind::storage(PRISM_BIND_TARGET, lut_.view)});
  pushConstants(cmd, program, gpu::LutPush{kSize, kSamples});
  vkCmdDispatch(cmd, 1, kSize, 1);  // a workgroup per row
  pipelineBarrier(cmd, {}, {imageBarrier(lut_.image, state::computeWrite, kReadyState)});
  runner.submitAndWait();
}

}  // namespace prism
