// Images and cube maps in host memory, and the cube's mip chain: the types every layer above
// passes around (files, the CPU reference, read-backs from the device).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace prism {

struct ImageData {
  uint32_t width = 0, height = 0;
  uint32_t channels = 4;
  std::vector<float> pixels;  // row-major, top row first, `channels` floats per pixel
  // Read from an integer file not tagged linear (8/16-bit PNG, JPEG, ...): values are display
  // (sRGB) encoded, as stored; radiance needs srgbToLinear first.
  bool displayEncoded = false;
  float& at(uint32_t x, uint32_t y, uint32_t c) { return pixels[(size_t(y) * width + x) * channels + c]; }
  float at(uint32_t x, uint32_t y, uint32_t c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// The sRGB transfer function undone (IEC 61966-2-1) on the RGB channels; clears displayEncoded.
void srgbToLinear(ImageData& image);

// The same image without its alpha channel (RGBA -> RGB).
ImageData dropAlpha(const ImageData& rgba);

// A cube map in the Vulkan layer convention of docs/CONVENTIONS.md: faces in layer order (+X, -X,
// +Y, -Y, +Z, -Z), each an N x N RGBA float image, texel (i, j) centred on
// cubeDirection(face, ((i, j) + 0.5) / N).
struct CubeImage {
  uint32_t size = 0;  // face size N
  std::array<ImageData, 6> faces;
};

// A blank cube (all texels zero, alpha zero) of face size n.
CubeImage makeCube(uint32_t n);

// Calls f(face, i, j) for every texel of a cube of face size n, in the order face, row j, column i
// (texel index (face * n + j) * n + i).
template <class F>
void forEachCubeTexel(uint32_t n, F&& f) {
  for (uint32_t face = 0; face < 6; ++face)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) f(face, i, j);
}

// A mip-mapped cube: levels[0] is size N, levels[l] size max(1, N >> l).
struct CubeMips {
  std::vector<CubeImage> levels;
  // Where each level's texels lie (shaders/cube_map.h, gridST): PRISM_GRID_CENTRES (0, Vulkan's
  // texels) or PRISM_GRID_EDGES (1, OpenEXR's pixel positions, written to a file without resampling).
  uint32_t grid = 0;
};

// The next level of a cube's mip chain (size N/2, N even): each texel the solid-angle weighted mean
// of the 2 x 2 texels below it, exactly as shaders/mip_downsample.comp builds it on the GPU.
CubeImage downsampleCube(const CubeImage& cube);

// The whole chain of `level0` down to 1 x 1 by downsampleCube (the chain the GPU builds).
CubeMips cubeMipChain(const CubeImage& level0);

}  // namespace prism
