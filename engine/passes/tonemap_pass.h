// HDR target to the displayable RGBA8 image (sRGB-encoded values), in compute.
#pragma once
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class TonemapPass {
 public:
  TonemapPass(const Context& ctx, uint32_t width, uint32_t height);
  // `hdrView` must be in kHdrReadyState (passes/hdr_target.h). Leaves the output in kLdrReadyState.
  void record(VkCommandBuffer cmd, VkImageView hdrView, float exposure);
  const Image& ldr() const { return ldr_; }
  static constexpr ImageState kLdrReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                            VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};

 private:
  const Context& ctx_;
  Image ldr_;
  Program program_;
};

}  // namespace prism
