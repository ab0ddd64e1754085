#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: specialization constants of every scalar kind, one derived through an operation,
// one sizing an array and one choosing a branch, written out for an exact check on the CPU.
#include "shared.h"

layout(local_size_x = 1) in;
layout(constant_id = 0) const uint kU = 7u;
layout(constant_id = 1) const int kI = -3;
layout(constant_id = 2) const float kF = 0.25;
layout(constant_id = 3) const bool kB = false;
layout(constant_id = 4) const uint kN = 2u;
const uint kDerived = kU * 3u + 1u;  // an OpSpecConstantOp

layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer OutBlock { uint values[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x: added to the array's entries

void main() {
  uint table[kN];
  for (uint i = 0u; i < kN; ++i) table[i] = i * i + params.x;
  values[0] = kU;
  values[1] = uint(kI);
  values[2] = floatBitsToUint(kF * 3.0);
  values[3] = kDerived;
  values[4] = kN;
  values[5] = table[kN - 1u];
  if (kB) values[6] = 0xB001u;
  else values[6] = 0xF00Du;
}
