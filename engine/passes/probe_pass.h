// The dynamic probe: a compute pass renders the six faces of the cube's level 0 from the probe
// position, a second pass builds the mip chain one level at a time (all faces per dispatch).
// After recordMips() the cube is ready to sample in fragment shaders.
#pragma once
#include "passes/mip_chain.h"
#include "shared.h"
#include "passes/trace_features.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class ProbePass {
 public:
  // `shapes`: what the probe's rays may hit (shapeMask of the scene without the hero).
  // `shapes`, `textured`: the trace shaders' specialization constants 1 and 2 (shared.h).
  ProbePass(const Context& ctx, uint32_t faceSize, uint32_t levels, const TraceFeatures& features = {});

  // Renders all six faces, discarding the cube's previous contents.
  void recordRender(VkCommandBuffer cmd, std::span<const Bind> scene);
  // Renders faces [firstFace, firstFace + faceCount) of level 0 and keeps the others. With
  // `complete` the cube is left ready for recordMips() (this slice ends a cycle); otherwise the
  // slice's faces return to kReadyState (level 0 stays sampleable between slices).
  void recordSlice(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount, bool complete);
  void recordMips(VkCommandBuffer cmd);

  const Image& cube() const { return cube_; }
  VkSampler sampler() const { return sampler_; }
  uint32_t faceSize() const { return cube_.desc.width; }
  uint32_t levels() const { return cube_.desc.mipLevels; }
  // The state the cube is left in after recordMips().
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  Image cube_;
  UniqueSampler sampler_;
  Program render_;
  MipChain mips_;
};

}  // namespace prism
