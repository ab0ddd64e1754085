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
// Details: the face and (s, t) come from cubeFace / cubeFaceST; the four taps are the texels around
// (s, t)·N − ½. A tap off one edge is turned into a direction on the extended face plane with
// cubeDirection and re-projected, which lands on the neighbour's edge texel of the same row. A tap
// off two edges (beyond a corner, where no texel exists) takes the mean of the three texels that meet
// at that corner, as OpenGL's seamless rule does, so the three faces agree at the corner point.
// As on the GPU, the neighbour's texel in the same row sits up to 1/(N-1) (face-plane units) further
// along the edge than the tap it stands for, so samples within half a texel of an edge are shifted
// along it by up to ~0.14 texel near the corners; exact at texel centres and continuous everywhere.
// Faces must be 4-channel N x N (as makeCube gives); throws prism::Error otherwise or for an empty cube.
glm::vec4 sampleCube(const CubeImage& cube, glm::vec3 dir);

// A cube of face size n whose texel (i, j) is the lat-long image bilinearly sampled at latLongUV of
// its centre direction. Lat-long pixels are centred at ((x, y) + ½) / (W, H) as the GPU sampler sees
// them; u wraps, v is clamped. (ImfEnvmap.h puts the first and last pixels exactly on u = 0 and 1,
// so OpenEXR's own lat-long files are read up to half a pixel off, as by the GPU sampler.)
// Any channel count: rgb from the first three (grey replicated), alpha 1
// unless the image has 4 channels. Throws prism::Error for an empty image or n == 0.
CubeImage cubeFromLatLong(const ImageData& latlong, uint32_t n);

// A mip-mapped cube: levels[0] is size N, levels[l] size max(1, N >> l).
struct CubeMips {
  std::vector<CubeImage> levels;
};

// The next level of a cube's mip chain (size N/2, N even): each texel the solid-angle weighted mean
// of the 2 x 2 texels below it, exactly as shaders/mip_downsample.comp builds it on the GPU.
CubeImage downsampleCube(const CubeImage& cube);

}  // namespace prism
