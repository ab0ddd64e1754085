// The quadrature prefilter's cells: for every texel of the mips from firstMip up of a cube (a
// cell), its power (mean radiance x solid angle), its luminance centroid and its spread about it,
// from the cube's luminance moments (cube_moments.comp at firstMip, straight from level 0;
// MipChain's solid-angle weighted means above: the luminance-weighted mean direction m, whose
// normalization is the centroid and 1 - |m|^2 the spread) and cube_cells.comp. What
// PrefilterMethod::Quadrature reads, so that a sun inside a coarse cell is integrated where it is,
// not at the cell's centre.
#pragma once
#include "passes/mip_chain.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class CubeMoments {
 public:
  // For `source`: a cube with its mips, sampled (rgba, any float format). Cells are made for mips
  // firstMip and coarser (the moments themselves start at level 0).
  CubeMoments(const Context& ctx, const Image& source, uint32_t firstMip = 0);
  // Computes the cells of the source's current contents (every mip in a shader-read state visible
  // to compute); leaves them in kReadyState.
  void record(VkCommandBuffer cmd) const;

  VkImageView cellLayers() const { return cellLayers_.get(); }    // centroid (xyz), spread (w); every mip, as a 2D array
  VkImageView powerLayers() const { return powerLayers_.get(); }  // power (rgb), horizon half-height (w); likewise
  VkSampler sampler() const { return sampler_.get(); }            // nearest: the views are read by texelFetch
  uint32_t size() const { return cells_.desc.width; }
  uint32_t levels() const { return cells_.desc.mipLevels; }
  uint32_t firstMip() const { return firstMip_; }

  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  const Image& source_;
  uint32_t firstMip_;
  Image cells_, power_;
  UniqueImageView sourceLayers_, cellLayers_, powerLayers_;
  UniqueSampler sampler_;
  Program moments_, cellsProgram_;
  MipChain mips_;
};

}  // namespace prism
