// Diffuse irradiance of a radiance cube as 9 RGB spherical-harmonic coefficients (sh_project.comp,
// one workgroup, a fixed-order reduction), in a buffer the shading pass and the host read.
#pragma once
#include "passes/cube_moments.h"
#include "shared.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class IrradiancePass {
 public:
  // Projects the first mip of at most `maxFace` texels a side: band-2 SH needs little resolution
  // (32, each frame), but a sun's position in a coarse texel moves the first bands by a few per
  // cent of their value, so a file's attribute (bake) projects a fine level (256: texels of 0.35
  // degrees; one workgroup sums them all, so not finer).
  explicit IrradiancePass(const Context& ctx, uint32_t maxFace = kFrameFace);
  static constexpr uint32_t kFrameFace = 32, kFileFace = 256;
  // `source`: a cube with its mips in a shader-read state visible to compute. Leaves the SH buffer
  // readable by fragment shaders and the host.
  void record(VkCommandBuffer cmd, const Image& source, VkSampler sampler);
  // The same from a cube's quadrature cells (recorded before): their power at their centroids, the
  // basis averaged over their spreads (sh_cells.comp), from the first mip of at most kCellsFace
  // texels a side (or the cells' first): a sun in a coarse cell projects from where it is.
  void record(VkCommandBuffer cmd, const CubeMoments& cells);
  static constexpr uint32_t kCellsFace = 32;
  VkBuffer buffer() const { return sh_.buffer; }
  uint32_t maxFace() const { return maxFace_; }
  gpu::GpuSH read() const;  // host copy of the last computed coefficients (after a wait); zero before

 private:
  const Context& ctx_;
  uint32_t maxFace_;
  Buffer sh_;
  Program program_, cellsProgram_;
};

}  // namespace prism
