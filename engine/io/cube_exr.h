// Cube maps as OpenEXR environment maps (ImfEnvmap.h): one N x 6N image, faces stacked +X, -X, +Y,
// -Y, +Z, -Z, with the envmap attribute set to ENVMAP_CUBE.
//
// OpenEXR's faces are not Vulkan layers: seen against docs/CONVENTIONS.md, the ±X and ±Z faces are
// mirrored left-right and the ±Y faces top-bottom, and pixels 0 and N-1 of a face lie exactly on the
// cube's edges (Imf::CubeMap::direction), where Vulkan's texel centres are at (i + ½)/N. So nothing
// is copied: every file pixel is resampled with sampleCube along Imf::CubeMap::direction, and every
// texel read back is resampled (bilinear within the OpenEXR face) along cubeDirection.
#pragma once
#include <filesystem>
#include <vector>

#include "io/cube_sampling.h"

namespace prism {

struct CubeExrMeta {
  std::vector<float> roughness;     // one per level of CubeMips (the GGX roughness it was prefiltered for)
  std::vector<float> irradianceSH;  // 27 floats: 9 RGB coefficients, l = 0..2, m = -l..l
};

// Writes one tiled, mip-mapped (MIPMAP_LEVELS, ROUND_DOWN, zip) OpenEXR file with R, G, B channels
// (HALF when `half`, else FLOAT; alpha is dropped), envmap = ENVMAP_CUBE, and the header attributes
// "roughness" and "irradianceSH" (FloatVectorAttribute, each only when non-empty) and
// "prismCubeLevels" (int, mips.levels.size()). File level L (N>>L x 6(N>>L)) is mips.levels[L].
// OpenEXR wants the whole mip chain of the N x 6N image, floor(log2 6N) + 1 levels, more than a
// cube's log2 N + 1: cube levels beyond mips.levels are each downsampleCube of the cube level above
// (solid-angle weighted, as the engine's probe mips are), and the last two file levels (1 x 3, 1 x 1; not cubes) a 2 x 2
// box of the file level above (ROUND_DOWN drops the odd last row). Readers here ignore those.
// Requires: at least one level, N a power of two, level L of size max(1, N >> L) with 4-channel
// faces, at most log2 N + 1 levels, roughness empty or one per level, irradianceSH empty or 27 floats.
// Throws prism::Error naming the file. Atomic: written to a temporary file in the same directory and
// renamed over `path` only after a complete write; the temporary is removed on any failure.
void writeCubeExr(const std::filesystem::path& path, const CubeMips& mips, const CubeExrMeta& meta, bool half = true);

struct CubeExr {
  CubeMips mips;
  CubeExrMeta meta;
};

// Reads a cube-map OpenEXR file (scanline or tiled, any channel type; R, G, B or Y, alpha if present,
// else 1) into Vulkan-convention cube levels of the file's face size N. Tiled mip-mapped files give
// their cube-shaped levels (face size N >> L, 6 faces high), as many as "prismCubeLevels" says when
// present; other files give level 0. The header's "roughness" / "irradianceSH" are returned (empty
// when absent). Throws prism::Error naming the file when it is missing or unreadable, has no envmap
// attribute or a non-cube one, or a data window that is not N x 6N.
CubeExr readCubeExr(const std::filesystem::path& path);

}  // namespace prism
