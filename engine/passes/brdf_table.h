// The split-sum BRDF table (brdf_lut.comp): scale and bias of F0 for the GGX specular lobe by
// (n.v, roughness), and the lobe's hemispherical average albedo per roughness (multiple-scattering
// compensation), computed once when it is made. Every renderer of the material model reads it
// (SceneGpu binds it with the scene).
#pragma once
#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace prism {

class BrdfTable {
 public:
  BrdfTable(const Context& ctx, CommandRunner& runner);
  const Image& image() const { return lut_; }
  VkSampler sampler() const { return sampler_; }

  static constexpr uint32_t kSize = PRISM_LUT_GROUP;  // a workgroup per row
  static constexpr uint32_t kSamples = 1024;  // importance samples per entry
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  Image lut_;
  UniqueSampler sampler_;
};

}  // namespace prism
