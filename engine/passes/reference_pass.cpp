#include "passes/reference_pass.h"

#include <algorithm>

#include "shared.h"

namespace prism {

ReferencePass::ReferencePass(const Context& ctx, uint32_t width, uint32_t height, uint32_t samples, const TraceFeatures& features)
    : ctx_(ctx),
      program_(createComputeProgram(ctx, loadShader(ctx, "reference.comp"), sizeof(gpu::ReferencePush),
                                    {PRISM_REFERENCE_GROUP, PRISM_REFERENCE_GROUP, 1}, features.constants())),
      samples_(std::max(1u, samples)) {
  ImageDesc d;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.width = width;
  d.height = height;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  hdr_ = createImage(ctx, d);
}

std::vector<uint8_t> ReferencePass::objectMask(const ImageData& referenceHdr, uint32_t object) {
  std::vector<uint8_t> mask(size_t(referenceHdr.width) * referenceHdr.height);
  for (size_t k = 0; k < mask.size(); ++k)
    mask[k] = referenceHdr.pixels[k * referenceHdr.channels + referenceHdr.channels - 1] == float(object + 1);
  return mask;
}

void ReferencePass::record(VkCommandBuffer cmd, std::span<const Bind> scene) {
  ImageState before{kHdrReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, before, state::computeWrite)});
  bindProgram(ctx_, cmd, program_, {Bind::storage(PRISM_BIND_REFERENCE, hdr_.view)}, scene);
  uint32_t w = hdr_.desc.width, h = hdr_.desc.height;
  pushConstants(cmd, program_, gpu::ReferencePush{w, h, samples_});
  vkCmdDispatch(cmd, groupCount(w, PRISM_REFERENCE_GROUP), groupCount(h, PRISM_REFERENCE_GROUP), 1);
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, state::computeWrite, kHdrReadyState)});
}

}  // namespace prism
