// Builds the box-filtered mip chain of a cube image, one dispatch per level over all six faces
// (mip_downsample.comp). Used for the probe's radiance and for the distant environment.
#pragma once
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class MipChain {
 public:
  explicit MipChain(const Context& ctx);
  // Expects level `from` written by compute (state::computeWrite) and every other level in GENERAL;
  // builds the levels coarser than `from` and leaves the whole image in `after`.
  void record(VkCommandBuffer cmd, const Image& cube, ImageState after, uint32_t from = 0) const;

 private:
  const Context& ctx_;
  Program program_;
};

}  // namespace prism
