#include "frame/probe_file.h"

namespace prism {

CubeExrMeta prefilterMeta(const PrefilterPass& prefilter, const IrradiancePass& irradiance) {
  CubeExrMeta meta;
  meta.roughness = prefilter.roughnessPerLevel();
  const gpu::GpuSH sh = irradiance.read();
  for (const auto& c : sh.coeffs) meta.irradianceSH.insert(meta.irradianceSH.end(), {c.r, c.g, c.b});
  return meta;
}

void writeProbeFile(const std::filesystem::path& path, CommandRunner& runner, const PrefilterPass& prefilter,
                    const IrradiancePass& irradiance) {
  writeCubeExr(path, prefilter.read(runner), prefilterMeta(prefilter, irradiance), true);
}

}  // namespace prism
