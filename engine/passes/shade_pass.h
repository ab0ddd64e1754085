// The graphics pass: the environment behind everything, then the objects rasterized with
// dynamic rendering into an HDR target, shaded with the frame's probe.
#pragma once
#include "scene/scene.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {


// What the shading pass reads of the frame's probe.
struct ProbeLighting {
  VkImageView prefiltered;  // cube, all levels, shader-read-only
  VkSampler sampler;
  uint32_t levels;
  VkBuffer irradianceSH;  // GpuSH
  VkImageView brdfLut;
  VkSampler lutSampler;
};

class ShadePass {
 public:
  ShadePass(const Context& ctx, uint32_t width, uint32_t height);

  // Leaves the HDR target in `kHdrReadyState` for the tone mapper.
  void record(VkCommandBuffer cmd, const Scene& scene, double time, std::span<const Bind> sceneBinds,
              const ProbeLighting& probe);

  const Image& hdr() const { return hdr_; }
  static constexpr ImageState kHdrReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
                                            VK_IMAGE_LAYOUT_GENERAL};
  static constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
  static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

 private:
  const Context& ctx_;
  Image hdr_, depth_;
  Program sky_, objects_;
};

}  // namespace prism
