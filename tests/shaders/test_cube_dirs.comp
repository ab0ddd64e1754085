#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: samples a cube (nearest, level 0) along arbitrary directions and writes what the
// sampler returned, to compare with the CPU's cubeFace / cubeFaceST at edges, corners and ties.
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP) in;
layout(binding = PRISM_BIND_PROBE) uniform usamplerCube cube;
layout(std430, binding = PRISM_BIND_SOURCE) readonly buffer InBlock { vec4 dirs[]; };
layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer OutBlock { uint values[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x count

void main() {
  uint id = gl_GlobalInvocationID.x;
  if (id < params.x) values[id] = textureLod(cube, dirs[id].xyz, 0.0).r;
}
