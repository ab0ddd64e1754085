// A prefiltered probe as the OpenEXR cube file of the README (`prism bake`, `capture --dump-probe`):
// every level of the cube read back, with its roughness per level and the irradiance SH.
#pragma once
#include <filesystem>

#include "io/cube_exr.h"
#include "passes/irradiance_pass.h"
#include "passes/prefilter_pass.h"

namespace prism {

// The file's header attributes: roughness per level, irradiance as 27 floats.
CubeExrMeta prefilterMeta(const PrefilterPass& prefilter, const IrradiancePass& irradiance);

struct ProbeFile {
  CubeMips mips;  // on PRISM_GRID_EDGES: OpenEXR's own pixel directions
  CubeExrMeta meta;
};

// A radiance cube (`source`, with its mips, shader-readable by compute; `sampler` filters it)
// prefiltered for a file: every level computed at OpenEXR's pixel directions (PRISM_GRID_EDGES,
// so nothing is resampled on the way into the file), with `settings` (its grid and computed levels
// overridden) and the bright split of `brightTexels` in blocks of `brightBlock` (bake: single texels), and the irradiance SH
// from a fine level of the source (IrradiancePass::kFileFace). Records, submits and waits.
ProbeFile filterForFile(const Context& ctx, CommandRunner& runner, const Image& source, VkSampler sampler,
                        const PrefilterSettings& settings, uint32_t brightTexels, uint32_t brightBlock = 1);

}  // namespace prism
