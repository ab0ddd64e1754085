#version 460
#extension GL_GOOGLE_include_directive : require
// One level of the probe's mip chain for all six faces (z = face): each texel is the mean of the
// 2x2 texels below it. Run once per level; the pass is the same for every (face, mip).
#include "shared.h"

layout(local_size_x = PRISM_MIP_GROUP, local_size_y = PRISM_MIP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE, rgba32f) uniform readonly image2DArray src;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray dst;
layout(push_constant) uniform PushBlock { MipPush pc; };

void main() {
  uint n = pc.size.x;
  ivec3 p = ivec3(gl_GlobalInvocationID.xy, gl_GlobalInvocationID.z);
  if (p.x >= int(n) || p.y >= int(n)) return;
  ivec3 s = ivec3(p.xy * 2, p.z);
  vec4 sum = imageLoad(src, s) + imageLoad(src, s + ivec3(1, 0, 0)) + imageLoad(src, s + ivec3(0, 1, 0)) +
             imageLoad(src, s + ivec3(1, 1, 0));
  imageStore(dst, p, 0.25 * sum);
}
