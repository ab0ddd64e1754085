#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: out[i] = i * a + b, checked exactly on the CPU.
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP) in;
layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer OutBlock { uint values[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x count, y a, z b

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < params.x) values[i] = i * params.y + params.z;
}
