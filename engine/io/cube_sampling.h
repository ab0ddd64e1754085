// Sampling host cubes (base/host_image.h) as the GPU does, and building them from lat-long images.
#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "base/host_image.h"

namespace prism {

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


}  // namespace prism
