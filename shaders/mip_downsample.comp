#version 460
#extension GL_GOOGLE_include_directive : require
// One level of a cube's mip chain for all six faces (z = face): each texel is the solid-angle
// weighted mean of the 2x2 texels below it, so that every texel of every level holds the mean
// radiance over its own solid angle (a plain box average over-weights the small corner texels and
// adds energy where bright texels sit near face corners). Run once per level: one pass over
// (face, mip).
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_MIP_GROUP, local_size_y = PRISM_MIP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE, rgba32f) uniform readonly image2DArray src;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray dst;
layout(push_constant) uniform PushBlock { MipPush pc; };

void main() {
  uint n = pc.size;
  ivec3 p = ivec3(gl_GlobalInvocationID.xy, gl_GlobalInvocationID.z);
  if (p.x >= int(n) || p.y >= int(n)) return;
  ivec3 s = ivec3(p.xy * 2, p.z);
  uint m = 2u * n;  // source face size
  vec4 sum = vec4(0.0);
  float weight = 0.0;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      ivec3 q = s + ivec3(dx, dy, 0);
      float w = cubeTexelSolidAngle(uint(q.x), uint(q.y), m);
      sum += w * imageLoad(src, q);
      weight += w;
    }
  imageStore(dst, p, sum / weight);
}
