// GGX (Trowbridge-Reitz) distribution, its importance sampling and low-discrepancy points, shared
// by C++ (glm: the kernel fitter, the BRDF table reference) and GLSL (prefilter, BRDF LUT, shading).
// alpha = roughness^2 (perceptual roughness, as glTF).
#ifndef PRISM_GGX_H
#define PRISM_GGX_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace prism::gpu {
using namespace glm;
using uint = std::uint32_t;
#define PRISM_FN inline
PRISM_FN uint bitfieldReverse(uint b) {
  b = (b << 16u) | (b >> 16u);
  b = ((b & 0x00ff00ffu) << 8u) | ((b & 0xff00ff00u) >> 8u);
  b = ((b & 0x0f0f0f0fu) << 4u) | ((b & 0xf0f0f0f0u) >> 4u);
  b = ((b & 0x33333333u) << 2u) | ((b & 0xccccccccu) >> 2u);
  b = ((b & 0x55555555u) << 1u) | ((b & 0xaaaaaaaau) >> 1u);
  return b;
}
#else
#define PRISM_FN
#endif

#ifndef PRISM_PI
#define PRISM_PI 3.14159265358979323846
#endif

// Point i of the n-point Hammersley set. The radical inverse keeps 24 bits so that the float is
// exact (a 32-bit value would round, possibly to 1.0).
PRISM_FN vec2 hammersley(uint i, uint n) {
  return vec2((float(i) + 0.5f) / float(n), float(bitfieldReverse(i) >> 8u) * (1.0f / 16777216.0f));
}

// D(h) for cos(theta_h) = NdotH. The denominator is sin^2 + a^2 cos^2 written as
// (1 - c)(1 + c) + a^2 c^2: 1 - c is exact near c = 1, where (a^2 - 1) c^2 + 1 cancels.
PRISM_FN float ggxD(float NdotH, float a) {
  float a2 = a * a;
  float c2 = NdotH * NdotH;
  float d = (1.0f - NdotH) * (1.0f + NdotH) + a2 * c2;
  return a2 / (float(PRISM_PI) * d * d);
}

// A half vector in the frame where z is the normal, distributed as D(h) cos(theta_h), and D(h)
// (xyz, w). From the inverse CDF cos^2 = (1 - u) / ((1 - u) + a^2 u), written so that nothing
// cancels: 1 - u is exact for the 24-bit u of hammersley(), sin^2 = a^2 u / ((1 - u) + a^2 u)
// comes without 1 - cos^2, and D = ((1 - u) + a^2 u)^2 / (pi a^2) without the cancelling D(cos).
// (The textbook 1 + (a^2 - 1) u loses every digit when a^2 is below float precision: at
// a = 1e-4 it gave cos = 1 where the true value is 0.9993.)
PRISM_FN vec4 sampleGgx(vec2 xi, float a) {
  float phi = float(2.0 * PRISM_PI) * xi.x;
  float a2 = a * a;
  float q = (1.0f - xi.y) + a2 * xi.y;
  float cosTheta = sqrt((1.0f - xi.y) / q);
  float sinTheta = sqrt(a2 * xi.y / q);
  return vec4(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta, q * q / (float(PRISM_PI) * a2));
}

PRISM_FN vec3 sampleGgxHalfVector(vec2 xi, float a) { return vec3(sampleGgx(xi, a)); }

// An orthonormal basis whose third column is n (Duff et al. 2017, branchless).
PRISM_FN mat3 basisAround(vec3 n) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float b = n.x * n.y * a;
  return mat3(vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x), vec3(b, s + n.y * n.y * a, -n.y), n);
}

// Per-sample LOD for a sample of pdf `pdf` (per steradian) out of `count`, reading a cube whose
// level 0 has faces of `size` texels: the level whose texel solid angle matches the sample's
// (Krivanek & Colbert 2008), plus `bias` levels (theirs is 1: blur that hides the noise of bright
// texels; after the bright split the residual is smooth and a bias of 0.25 is more accurate).
PRISM_FN float sampleLod(float pdf, uint count, float size, float bias) {
  float omegaS = 1.0f / (float(count) * pdf);
  float omegaP = float(4.0 * PRISM_PI) / (6.0f * size * size);
  return max(0.5f * log2(omegaS / omegaP) + bias, 0.0f);
}
PRISM_FN float sampleLod(float pdf, uint count, float size) { return sampleLod(pdf, count, size, 1.0f); }

// The prefilter's importance sample i of `count` for GGX `a` with N = V = R, in the frame whose z
// is R: xyz the direction l = reflect(-z, h) = 2 (z.h) h - z (so z is n.l; at most 0: below the
// horizon, not taken), w its LOD in a source of faces of `size` texels at LOD bias `bias`, at most
// `maxLod` (pdf(l) = D(h) (n.h) / (4 (v.h)) = D(h) / 4 for n = v). prefilter.comp takes the samples
// so, and PrefilterPass makes its sample tables from it.
PRISM_FN vec4 prefilterSample(uint i, uint count, float a, float size, float bias, float maxLod) {
  vec4 hD = sampleGgx(hammersley(i, count), a);
  vec3 h = vec3(hD);
  vec3 l = 2.0f * h.z * h - vec3(0.0f, 0.0f, 1.0f);
  float pdf = hD.w * 0.25f;
  return vec4(l, min(sampleLod(pdf, count, size, bias), maxLod));
}

// The prefilter's GGX weight with N = V = R (the reference's, before its solid angle and its
// integral W) as a function of e = |R - l|^2: g(e) = (a^2 / d)^2 (n.l), n.l = 1 - e / 2,
// d = a^2 + k e, k = (1 - a^2) / 4 (a = alpha; 0 below the horizon, e >= 2); and (y) its
// Laplace-Beltrami operator on the unit sphere. For a zonal f(theta) = g(e), e = 2 - 2 cos(theta):
// lap f = f'' + cot(theta) f' = 4 e (1 - e / 4) g''(e) + 4 (1 - e / 2) g'(e). The mean of f over a
// small patch around l with spread s^2 = E|x - l|^2 is f(l) + s^2 lap f / 4 (isotropic patch).
PRISM_FN vec2 ggxLobeWeightAndLaplacian(float e, float a2) {
  if (e >= 2.0f) return vec2(0.0f);
  float k = 0.25f * (1.0f - a2);
  float id = 1.0f / (a2 + k * e);
  float nl = 1.0f - 0.5f * e;
  float a4id2 = a2 * a2 * id * id;
  float g = a4id2 * nl;
  float g1 = -a4id2 * (2.0f * k * id * nl + 0.5f);
  float g2 = a4id2 * k * id * (6.0f * k * id * nl + 2.0f);
  return vec2(g, 4.0f * e * (1.0f - 0.25f * e) * g2 + 4.0f * nl * g1);
}

// The lobe's width for the quadrature's near field: at the chord |R - l| = 2 alpha / sqrt(1 - alpha^2)
// the weight's (a^2 / d)^2 is a quarter of its peak; at most 0.5 (rough lobes: the near field,
// three widths, is then 1.5).
PRISM_FN float ggxLobeWidth(float alpha) {
  return min(2.0f * alpha * inversesqrt(max(1.0f - alpha * alpha, 1e-4f)), 0.5f);
}

// The lobe's mean over a small isotropic patch of light with spread s2 = E|x - c|^2 about its
// centroid at e = |R - c|^2: w + s2 lap w / 4, clamped at 0 (no horizon band: for a patch far
// smaller than the hemisphere; the bright list's blocks, and ggxCellWeight below).
PRISM_FN float ggxSpreadWeight(float e, float a2, float s2) {
  const vec2 w = ggxLobeWeightAndLaplacian(e, a2);
  return max(w.x + 0.25f * s2 * w.y, 0.0f);
}

// The weight of a quadrature cell (prefilter.comp) whose light has its centroid at e = |R - c|^2,
// spread s2 = E|x - c|^2 about it and, across a horizon, half-height rho: w + s2 lap w / 4 (an
// isotropic patch), clamped at 0; where the cell straddles the horizon (|n.l| < rho), w is cut at
// n.l = 0 and has a kink no Taylor term sees, so its heights are taken as uniform over +-rho:
// (a^2/d)^2 E[max(n.l, 0)] = (a^2/d)^2 (n.l + rho)^2 / (4 rho).
PRISM_FN float ggxCellWeight(float e, float a2, float s2, float rho) {
  const float h = 1.0f - 0.5f * e;
  if (abs(h) < rho) {
    const float q = a2 / (a2 + 0.25f * (1.0f - a2) * e);
    return q * q * (h + rho) * (h + rho) / (4.0f * rho);
  }
  return ggxSpreadWeight(e, a2, s2);
}

#ifdef __cplusplus
}  // namespace prism::gpu
#endif
#endif
