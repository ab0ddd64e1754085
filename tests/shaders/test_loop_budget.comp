#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel for loop_budget.glsl: eight lanes; lane 0 runs a loop of params.x iterations, every
// lane then a loop of params.y (the others' work), and each writes what it counted and whether the
// check saw the budget spent.
#include "loop_budget.glsl"

layout(local_size_x = 8) in;
layout(std430, binding = 0) writeonly buffer OutBlock { uint values[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x, y: the loops' counts; z: 2 (the check's)

void main() {
  const uint lane = gl_LocalInvocationIndex;
  uint first = 0u, second = 0u;
  for (uint i = 0u; i < (lane == 0u ? params.x : 0u); ++i) ++first;
  for (uint i = 0u; i < params.y; ++i) ++second;
  values[3u * lane] = first;
  values[3u * lane + 1u] = second;
  values[3u * lane + 2u] = loopBudgetSpent(params.z) ? 1u : 0u;
}
