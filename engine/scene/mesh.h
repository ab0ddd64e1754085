// Triangle meshes generated for analytic shapes (the rasterized stand-ins of spheres).
#pragma once
#include <cstdint>
#include <vector>

#include "shared.h"

namespace prism {

struct Mesh {
  std::vector<gpu::GpuVertex> vertices;
  std::vector<uint32_t> indices;  // counter-clockwise triangles seen from outside
};

// A unit sphere at the origin: `rings` latitude bands, `segments` longitude segments.
Mesh makeUvSphere(uint32_t segments, uint32_t rings);

}  // namespace prism
