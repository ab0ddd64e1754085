// A cube map in host memory, in the Vulkan layer convention of docs/CONVENTIONS.md: faces in
// layer order (+X, -X, +Y, -Y, +Z, -Z), each an N x N RGBA float image, texel (i, j) centred on
// cubeDirection(face, ((i, j) + 0.5) / N).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "io/image_io.h"

namespace prism {

struct CubeImage {
  uint32_t size = 0;  // face size N
  std::array<ImageData, 6> faces;
};

// A blank cube (all texels zero, alpha zero) of face size n.
CubeImage makeCube(uint32_t n);

// Bilinear sample along `dir` (any length > 0) with seamless filtering across face edges and
// corners: a tap that falls off its face is re-projected onto the neighbouring face.
glm::vec4 sampleCube(const CubeImage& cube, glm::vec3 dir);

// A mip-mapped cube: levels[0] is size N, levels[l] size max(1, N >> l).
struct CubeMips {
  std::vector<CubeImage> levels;
};

}  // namespace prism
