#version 460
#extension GL_GOOGLE_include_directive : require
// The split-sum BRDF table (Karis 2013): for (N.V, roughness) at texel centres, the scale and bias
// applied to F0 in the specular integral of GGX with height-correlated Smith visibility.
// Computed once at start-up.
#include "ggx.h"
#include "shared.h"

layout(local_size_x = PRISM_LUT_GROUP, local_size_y = PRISM_LUT_GROUP) in;
layout(binding = PRISM_BIND_TARGET, rg32f) uniform writeonly image2D lut;
layout(push_constant) uniform PushBlock { LutPush pc; };

float visibility(float NdotV, float NdotL, float a) {
  float a2 = a * a;
  float gv = NdotL * sqrt(NdotV * NdotV * (1.0 - a2) + a2);
  float gl = NdotV * sqrt(NdotL * NdotL * (1.0 - a2) + a2);
  return 0.5 / max(gv + gl, 1e-12);
}

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  uint n = pc.size;
  if (p.x >= n || p.y >= n) return;
  float NdotV = (float(p.x) + 0.5) / float(n);
  float roughness = (float(p.y) + 0.5) / float(n);
  float a = roughness * roughness;
  vec3 V = vec3(sqrt(1.0 - NdotV * NdotV), 0.0, NdotV);
  float scale = 0.0, bias = 0.0;
  uint count = pc.samples;
  for (uint i = 0u; i < count; ++i) {
    vec3 H = sampleGgxHalfVector(hammersley(i, count), a);
    vec3 L = 2.0 * dot(V, H) * H - V;
    float NdotL = L.z, NdotH = H.z, VdotH = max(dot(V, H), 0.0);
    if (NdotL <= 0.0) continue;
    // f * NdotL / pdf with pdf = D NdotH / (4 VdotH): the D cancels.
    float g = visibility(NdotV, NdotL, a) * NdotL * 4.0 * VdotH / NdotH;
    float fc = pow(1.0 - VdotH, 5.0);
    scale += (1.0 - fc) * g;
    bias += fc * g;
  }
  imageStore(lut, ivec2(p), vec4(scale / float(count), bias / float(count), 0.0, 0.0));
}
