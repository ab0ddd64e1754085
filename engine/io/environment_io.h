// The distant environment from its files, as a host cube in the Vulkan convention: a lat-long
// .hdr/.exr (OpenEXR orientation), an OpenEXR cube map (envmap = cube), or six face images
// (+X, -X, +Y, -Y, +Z, -Z; each oriented as a Vulkan/GL cube layer).
#pragma once
#include <array>
#include <filesystem>

#include "io/cube_sampling.h"

namespace prism {

struct EnvironmentCube {
  CubeImage cube;
  size_t nonFinite = 0;  // NaN/Inf texels found in the input, stored as 0
  size_t negative = 0;   // negative texels, stored as 0
};

// Lat-long: resampled to a cube of face size bit_floor(width / 4) (clamped to 16..1024) with
// 2 x 2 supersampling per texel. Throws prism::Error naming the file for anything unreadable
// or of the wrong shape (lat-long not 2:1, cube data window not N x 6N).
EnvironmentCube loadEnvironmentFile(const std::filesystem::path& file);
EnvironmentCube loadEnvironmentFaces(const std::array<std::filesystem::path, 6>& faces);
// True when `file` is an OpenEXR file whose header says envmap = cube.
bool isCubeExr(const std::filesystem::path& file);

}  // namespace prism
