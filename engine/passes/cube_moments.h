// A cube's luminance moments over every cell of its mip pyramid (cube_moments.comp for level 0,
// MipChain for the rest): per cell, the luminance-weighted mean direction m, whose normalization is
// where the cell's light lies and 1 - |m|^2 how far it spreads about it. What the quadrature
// prefilter (PrefilterMethod::Quadrature) reads beside the source's own mips, so that a sun inside a
// coarse cell is integrated where it is, not at the cell's centre.
#pragma once
#include "passes/mip_chain.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class CubeMoments {
 public:
  // For `source`: a cube with its mips, sampled (rgba, any float format).
  CubeMoments(const Context& ctx, const Image& source);
  // Computes the moments of the source's current contents (its level 0 in a shader-read state
  // visible to compute); leaves them in kReadyState.
  void record(VkCommandBuffer cmd) const;

  VkImageView sourceLayers() const { return sourceLayers_.get(); }  // the source, every mip, as a 2D array
  VkImageView momentLayers() const { return momentLayers_.get(); }  // the moments, every mip, as a 2D array
  VkSampler sampler() const { return sampler_.get(); }              // nearest: the views are read by texelFetch
  uint32_t size() const { return moments_.desc.width; }
  uint32_t levels() const { return moments_.desc.mipLevels; }

  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  const Image& source_;
  Image moments_;
  UniqueImageView sourceLayers_, momentLayers_;
  UniqueSampler sampler_;
  Program program_;
  MipChain mips_;
};

}  // namespace prism
