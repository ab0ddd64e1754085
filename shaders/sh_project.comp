#version 460
#extension GL_GOOGLE_include_directive : require
// Diffuse irradiance as 9 RGB SH coefficients, from one mip of the source radiance cube: each
// texel's radiance times its exact solid angle projected on the real SH basis, reduced in one
// workgroup (deterministic order), then convolved with the clamped cosine (Ramamoorthi & Hanrahan
// 2001: A0 = pi, A1 = 2 pi / 3, A2 = pi / 4).
#include "cube_map.h"
#include "shared.h"
#include "sh_basis.glsl"

layout(local_size_x = PRISM_SH_GROUP) in;
layout(binding = PRISM_BIND_SOURCE) uniform samplerCube source;
layout(std430, binding = PRISM_BIND_SH) writeonly buffer ShBlock { GpuSH sh; };
layout(push_constant) uniform PushBlock { ShPush pc; };

shared vec3 partial[PRISM_SH_GROUP][9];

void main() {
  uint n = pc.size;
  uint lane = gl_LocalInvocationID.x;
  vec3 c[9];
  for (int k = 0; k < 9; ++k) c[k] = vec3(0.0);
  uint total = 6u * n * n;
  for (uint id = lane; id < total; id += PRISM_SH_GROUP) {
    uint face = id / (n * n), j = (id / n) % n, i = id % n;
    vec3 d = normalize(cubeDirection(face, (vec2(i, j) + 0.5) / float(n)));
    addSH9(c, textureLod(source, d, float(pc.mip)).rgb * cubeTexelSolidAngle(i, j, n), d);
  }
  for (int k = 0; k < 9; ++k) partial[lane][k] = c[k];
  barrier();
  for (uint stride = PRISM_SH_GROUP / 2u; stride > 0u; stride /= 2u) {
    if (lane < stride)
      for (int k = 0; k < 9; ++k) partial[lane][k] += partial[lane + stride][k];
    barrier();
  }
  if (lane < 9u) sh.coeffs[lane] = vec4(partial[0][lane] * cosineBand(lane), 0.0);
}
