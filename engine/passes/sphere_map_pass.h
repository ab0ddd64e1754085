// The sphere map (the lecture's classic, view dependent; docs/CONVENTIONS.md, *Sources*): made each frame from the prefiltered
// probe for the current view, level l from probe level l, in compute. Its size gives it the cube's
// memory: s = round(n sqrt 6) for a cube of face size n (s^2 = 6 n^2 texels).
#pragma once
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class SphereMapPass {
 public:
  // The map starts cleared to black in kReadyState (the shading pass binds it on every frame).
  SphereMapPass(const Context& ctx, CommandRunner& runner, uint32_t cubeFaceSize, uint32_t levels);

  // `probe` (the prefiltered cube, `levels` levels) in a compute-readable state; `frame` binds the
  // frame uniforms. Leaves the map in kReadyState.
  void record(VkCommandBuffer cmd, std::span<const Bind> frame, VkImageView probe, VkSampler sampler);

  const Image& image() const { return image_; }
  VkSampler sampler() const { return sampler_; }
  static uint32_t sizeFor(uint32_t cubeFaceSize);
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  Image image_;
  UniqueSampler sampler_;
  Program program_;
};

}  // namespace prism
