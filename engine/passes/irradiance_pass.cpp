#include "passes/irradiance_pass.h"

#include <algorithm>
#include <cstring>

#include "vk/barriers.h"

namespace prism {

IrradiancePass::IrradiancePass(const Context& ctx, uint32_t maxFace)
    : ctx_(ctx),
      maxFace_(maxFace),
      // Written as a storage buffer, read by the shading pass as a uniform one (shade_main.glsl).
      sh_(createBuffer(ctx, sizeof(gpu::GpuSH), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                       MemoryUse::Readback)),
      program_(createComputeProgram(ctx, loadShader(ctx, "sh_project.comp"), sizeof(gpu::ShPush), {PRISM_SH_GROUP, 1, 1})),
      cellsProgram_(createComputeProgram(ctx, loadShader(ctx, "sh_cells.comp"), sizeof(gpu::ShPush), {PRISM_SH_GROUP, 1, 1})) {
  std::memset(sh_.mapped, 0, sizeof(gpu::GpuSH));  // zero irradiance until (unless) it is computed
}

namespace {
void beforeWrite(VkCommandBuffer cmd, VkBuffer sh) {
  pipelineBarrier(cmd,
                  {bufferBarrier(sh, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_NONE,
                                 VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT)},
                  {});
}
void afterWrite(VkCommandBuffer cmd, VkBuffer sh) {
  pipelineBarrier(cmd,
                  {bufferBarrier(sh, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                                 VK_ACCESS_2_UNIFORM_READ_BIT | VK_ACCESS_2_HOST_READ_BIT)},
                  {});
}
}  // namespace

void IrradiancePass::record(VkCommandBuffer cmd, const CubeMoments& cells) {
  uint32_t mip = cells.firstMip();
  while ((cells.size() >> mip) > kCellsFace && mip + 1 < cells.levels()) ++mip;
  beforeWrite(cmd, sh_.buffer);
  bindProgram(ctx_, cmd, cellsProgram_,
              {Bind::sampled(PRISM_BIND_SOURCE_VIEW, cells.powerLayers(), cells.sampler()),
               Bind::sampled(PRISM_BIND_MOMENTS, cells.cellLayers(), cells.sampler()), Bind::buf(PRISM_BIND_SH, sh_.buffer)});
  pushConstants(cmd, cellsProgram_, gpu::ShPush{std::max(1u, cells.size() >> mip), mip});
  vkCmdDispatch(cmd, 1, 1, 1);
  afterWrite(cmd, sh_.buffer);
}

void IrradiancePass::record(VkCommandBuffer cmd, const Image& image, VkSampler sampler) {
  const uint32_t sourceSize = image.desc.width, sourceLevels = image.desc.mipLevels;
  // The first mip of at most maxFace_ texels a side.
  uint32_t mip = 0;
  while ((sourceSize >> mip) > maxFace_ && mip + 1 < sourceLevels) ++mip;
  beforeWrite(cmd, sh_.buffer);
  bindProgram(ctx_, cmd, program_, {Bind::sampled(PRISM_BIND_SOURCE, image.view, sampler), Bind::buf(PRISM_BIND_SH, sh_.buffer)});
  pushConstants(cmd, program_, gpu::ShPush{std::max(1u, sourceSize >> mip), mip});
  vkCmdDispatch(cmd, 1, 1, 1);
  afterWrite(cmd, sh_.buffer);
}

gpu::GpuSH IrradiancePass::read() const {
  gpu::GpuSH sh;
  std::memcpy(&sh, sh_.mapped, sizeof sh);
  return sh;
}

}  // namespace prism
