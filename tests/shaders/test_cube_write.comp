#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: compute writes each texel (face, i, j) of a storage cube with its own texel-centre
// direction, addressing texels as the probe render does.
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP) in;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray cubeOut;
layout(push_constant) uniform PushBlock { uvec4 params; };  // x face size

void main() {
  uint id = gl_GlobalInvocationID.x;
  uint n = params.x;
  if (id >= 6u * n * n) return;
  uint face = id / (n * n), j = (id / n) % n, i = id % n;
  imageStore(cubeOut, ivec3(i, j, face), vec4(normalize(cubeDirection(face, (vec2(i, j) + 0.5) / float(n))), 1.0));
}
