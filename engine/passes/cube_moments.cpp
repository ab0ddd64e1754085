#include "passes/cube_moments.h"

#include <algorithm>

#include "base/error.h"
#include "shared.h"

namespace prism {

namespace {
Image createCells(const Context& ctx, const Image& source) {
  if (!source.desc.cube) throw Error("CubeMoments: the source must be a cube");
  ImageDesc d;
  d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  d.width = d.height = source.desc.width;
  d.mipLevels = source.desc.mipLevels;
  d.cube = true;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  return createImage(ctx, d);
}
}  // namespace

CubeMoments::CubeMoments(const Context& ctx, const Image& source, uint32_t firstMip)
    : ctx_(ctx),
      source_(source),
      firstMip_(std::min(firstMip, source.desc.mipLevels - 1)),
      cells_(createCells(ctx, source)),
      power_(createCells(ctx, source)),
      sourceLayers_(createImageView(ctx, source, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 0, 6, source.desc.mipLevels)),
      cellLayers_(createImageView(ctx, cells_, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 0, 6, cells_.desc.mipLevels)),
      powerLayers_(createImageView(ctx, power_, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 0, 6, power_.desc.mipLevels)),
      sampler_(createSampler(ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST})),
      moments_(createComputeProgram(ctx, loadShader(ctx, "cube_moments.comp"), sizeof(gpu::MipPush),
                                    {PRISM_MIP_GROUP, PRISM_MIP_GROUP, 1})),
      cellsProgram_(createComputeProgram(ctx, loadShader(ctx, "cube_cells.comp"), sizeof(gpu::MipPush),
                                         {PRISM_MIP_GROUP, PRISM_MIP_GROUP, 1})),
      mips_(ctx) {}

void CubeMoments::record(VkCommandBuffer cmd) const {
  // Last time's reads finish before the cells are written again; their old contents are dropped.
  const ImageState previous{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(cells_.image, previous, state::computeWrite), imageBarrier(power_.image, previous, state::computeWrite)});
  const uint32_t n = cells_.desc.width, levels = cells_.desc.mipLevels;
  // The moments at the first mip the cells need, from level 0; MipChain's means above it; then
  // every such mip's cells in place (each texel reads and writes only itself).
  const uint32_t first = std::max(1u, n >> firstMip_);
  bindProgram(ctx_, cmd, moments_,
              {Bind::sampled(PRISM_BIND_SOURCE, source_.mipViews.at(0), sampler_.get()),
               Bind::storage(PRISM_BIND_TARGET, cells_.mipViews[firstMip_])});
  pushConstants(cmd, moments_, gpu::MipPush{first, firstMip_});
  vkCmdDispatch(cmd, groupCount(first, PRISM_MIP_GROUP), groupCount(first, PRISM_MIP_GROUP), 6);
  constexpr ImageState readWrite{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
  mips_.record(cmd, cells_, readWrite, firstMip_);
  for (uint32_t mip = firstMip_; mip < levels; ++mip) {
    const uint32_t m = std::max(1u, n >> mip);
    bindProgram(ctx_, cmd, cellsProgram_,
                {Bind::sampled(PRISM_BIND_SOURCE, sourceLayers_.get(), sampler_.get()),
                 Bind::storage(PRISM_BIND_MOMENTS, cells_.mipViews[mip]), Bind::storage(PRISM_BIND_TARGET, power_.mipViews[mip])});
    pushConstants(cmd, cellsProgram_, gpu::MipPush{m, mip});
    vkCmdDispatch(cmd, groupCount(m, PRISM_MIP_GROUP), groupCount(m, PRISM_MIP_GROUP), 6);
  }
  pipelineBarrier(cmd, {}, {imageBarrier(cells_.image, readWrite, kReadyState), imageBarrier(power_.image, state::computeWrite, kReadyState)});
}

}  // namespace prism
