// Diffuse irradiance of a radiance cube as 9 RGB spherical-harmonic coefficients (sh_project.comp,
// one workgroup, a fixed-order reduction), in a buffer the shading pass and the host read.
#pragma once
#include "shared.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class IrradiancePass {
 public:
  explicit IrradiancePass(const Context& ctx);
  // `source`: a cube with its mips in a shader-read state visible to compute. Leaves the SH buffer
  // readable by fragment shaders and the host.
  void record(VkCommandBuffer cmd, const Image& source, VkSampler sampler);
  VkBuffer buffer() const { return sh_.buffer; }
  gpu::GpuSH read() const;  // host copy of the last computed coefficients (after a wait); zero before

 private:
  const Context& ctx_;
  Buffer sh_;
  Program program_;
};

}  // namespace prism
