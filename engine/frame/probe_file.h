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

// Reads every level back and writes the file (half float; atomic). The last recordings of both
// passes must have finished.
void writeProbeFile(const std::filesystem::path& path, CommandRunner& runner, const PrefilterPass& prefilter,
                    const IrradiancePass& irradiance);

}  // namespace prism
