#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: for every texel (face, i, j) of an N x N cube, sample the cube with nearest
// filtering along cubeDirection(face, texel center) and write what the sampler returned; the
// cube holds each texel's own id, so the result must be the identity.
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP) in;
layout(binding = PRISM_BIND_PROBE) uniform usamplerCube cube;
layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer OutBlock { uint values[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x face size

void main() {
  uint n = params.x;
  uint id = gl_GlobalInvocationID.x;
  if (id >= 6u * n * n) return;
  uint face = id / (n * n);
  uint j = (id / n) % n;
  uint i = id % n;
  vec3 dir = cubeDirection(face, (vec2(i, j) + 0.5) / float(n));
  values[id] = textureLod(cube, dir, 0.0).r;
}
