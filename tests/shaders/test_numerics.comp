#version 460
#extension GL_GOOGLE_include_directive : require
// Test kernel: the shared headers' numerics (optics.h, cube_map.h, ggx.h) evaluated on the GPU for
// a list of hard cases, to compare with the same functions compiled for the CPU
// (tests/gpu/test_numerics.cpp). Case k reads cases[3k .. 3k+2] = (I, eta), (N, alpha),
// (hammersley index, hammersley count, cube face size, -) and writes out[6k .. 6k+5].
#include "cube_map.h"
#include "ggx.h"
#include "optics.h"
#include "shared.h"

layout(local_size_x = PRISM_TEST_GROUP) in;
layout(std430, binding = PRISM_BIND_SOURCE) readonly buffer InBlock { vec4 cases[]; };
layout(std430, binding = PRISM_BIND_TARGET) writeonly buffer OutBlock { vec4 results[]; };
layout(push_constant) uniform PushBlock { uvec4 params; };  // x count

void main() {
  uint k = gl_GlobalInvocationID.x;
  if (k >= params.x) return;
  vec3 I = cases[3u * k].xyz, N = cases[3u * k + 1u].xyz;
  float eta = cases[3u * k].w, alpha = cases[3u * k + 1u].w;
  uvec3 ints = uvec3(cases[3u * k + 2u].xyz);
  float cosI = -dot(N, I);
  vec2 xi = hammersley(ints.x, ints.y);
  vec4 hD = sampleGgx(xi, alpha);
  vec3 h = hD.xyz;
  results[6u * k] = vec4(reflectDir(I, N), fresnelDielectric(cosI, eta));
  results[6u * k + 1u] = vec4(refractDir(I, N, eta), fresnelSchlickDielectric(cosI, eta));
  results[6u * k + 2u] = vec4(vec3(cubeTexel(I, ints.z)), totalInternalReflection(cosI, eta) ? 1.0 : 0.0);
  results[6u * k + 3u] = vec4(xi, hD.w, ggxD(h.z, alpha));
  results[6u * k + 4u] = vec4(h, determinant(basisAround(normalize(N))));
  results[6u * k + 5u] = vec4(facingNormal(N, -I), 0.0);
}
