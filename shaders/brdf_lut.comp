#version 460
#extension GL_GOOGLE_include_directive : require
// The split-sum BRDF table (Karis 2013): for N.V at texel centres and roughness y / (n - 1) (rows
// on 0 and 1, so that no lookup extrapolates: surfaceModel reads row r (n - 1)), the scale A and
// bias B applied to F0 in the specular integral of GGX with height-correlated Smith visibility
// (E = A + B: the single-scattering lobe's directional albedo), and in the third channel the
// lobe's average albedo over the hemisphere, E_avg = 2 Int E(mu) mu dmu (the row's midpoint sum),
// which multiple-scattering compensation needs (Kulla & Conty 2017). One workgroup per roughness
// row (PRISM_LUT_GROUP = the table's size). Computed once, when the scene is uploaded.
#include "ggx.h"
#include "shared.h"

layout(local_size_x = PRISM_LUT_GROUP, local_size_y = 1) in;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2D lut;
layout(push_constant) uniform PushBlock { LutPush pc; };

shared float rowAlbedo[PRISM_LUT_GROUP];

float visibility(float NdotV, float NdotL, float a) {
  float a2 = a * a;
  float gv = NdotL * sqrt(NdotV * NdotV * (1.0 - a2) + a2);
  float gl = NdotV * sqrt(NdotL * NdotL * (1.0 - a2) + a2);
  return 0.5 / max(gv + gl, 1e-12);
}

void main() {
  uvec2 p = uvec2(gl_LocalInvocationID.x, gl_WorkGroupID.y);
  uint n = pc.size;  // == PRISM_LUT_GROUP (BrdfTable)
  float NdotV = (float(p.x) + 0.5) / float(n);
  float roughness = float(p.y) / float(n - 1u);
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
  scale /= float(count);
  bias /= float(count);
  rowAlbedo[p.x] = (scale + bias) * NdotV;
  barrier();
  // A fixed-order sum (deterministic): 2 sum E(mu_i) mu_i / n.
  float average = 0.0;
  for (uint i = 0u; i < n; ++i) average += rowAlbedo[i];
  imageStore(lut, ivec2(p), vec4(scale, bias, 2.0 * average / float(n), 0.0));
}
