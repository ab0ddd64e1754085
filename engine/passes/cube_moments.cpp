#include "passes/cube_moments.h"

#include "base/error.h"
#include "shared.h"

namespace prism {

namespace {
Image createMoments(const Context& ctx, const Image& source) {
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

CubeMoments::CubeMoments(const Context& ctx, const Image& source)
    : ctx_(ctx),
      source_(source),
      moments_(createMoments(ctx, source)),
      sourceLayers_(createImageView(ctx, source, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 0, 6, source.desc.mipLevels)),
      momentLayers_(createImageView(ctx, moments_, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, 0, 6, moments_.desc.mipLevels)),
      sampler_(createSampler(ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST})),
      program_(createComputeProgram(ctx, loadShader(ctx, "cube_moments.comp"), sizeof(gpu::MipPush),
                                    {PRISM_MIP_GROUP, PRISM_MIP_GROUP, 1})),
      mips_(ctx) {}

void CubeMoments::record(VkCommandBuffer cmd) const {
  // Last time's reads finish before the moments are written again; their old contents are dropped.
  const ImageState previous{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(moments_.image, previous, state::computeWrite)});
  const uint32_t n = moments_.desc.width;
  bindProgram(ctx_, cmd, program_,
              {Bind::sampled(PRISM_BIND_SOURCE, source_.mipViews.at(0), sampler_.get()),
               Bind::storage(PRISM_BIND_TARGET, moments_.mipViews[0])});
  pushConstants(cmd, program_, gpu::MipPush{n, 0});
  vkCmdDispatch(cmd, groupCount(n, PRISM_MIP_GROUP), groupCount(n, PRISM_MIP_GROUP), 6);
  mips_.record(cmd, moments_, kReadyState);
}

}  // namespace prism
