#version 460
#extension GL_GOOGLE_include_directive : require
// A compute load of known size for the timing-clock check (engine/frame/clock_check): each lane
// iterates a dependent chain of `pc.iterations` multiply-adds and stores the result (so none of it is
// optimized away).
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP, local_size_y = 1, local_size_z = 1) in;
layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer Out { float values[]; };
layout(push_constant) uniform PushBlock { ClockPush pc; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.lanes) return;
  float v = float(i) * 1e-6;
  for (uint k = 0u; k < pc.iterations; ++k) v = v * 0.999999 + 1e-7;
  values[i] = v;
}
