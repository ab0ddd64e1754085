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

// D(h) for cos(theta_h) = NdotH.
PRISM_FN float ggxD(float NdotH, float a) {
  float a2 = a * a;
  float d = NdotH * NdotH * (a2 - 1.0f) + 1.0f;
  return a2 / (float(PRISM_PI) * d * d);
}

// A half vector in the frame where z is the normal, distributed as D(h) cos(theta_h).
PRISM_FN vec3 sampleGgxHalfVector(vec2 xi, float a) {
  float phi = float(2.0 * PRISM_PI) * xi.x;
  float cosTheta = sqrt((1.0f - xi.y) / (1.0f + (a * a - 1.0f) * xi.y));
  float sinTheta = sqrt(max(0.0f, 1.0f - cosTheta * cosTheta));
  return vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
}

// An orthonormal basis whose third column is n (Duff et al. 2017, branchless).
PRISM_FN mat3 basisAround(vec3 n) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float b = n.x * n.y * a;
  return mat3(vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x), vec3(b, s + n.y * n.y * a, -n.y), n);
}

// Per-sample LOD for a sample of pdf `pdf` (per steradian) out of `count`, reading a cube whose
// level 0 has faces of `size` texels: the level whose texel solid angle matches the sample's
// (Krivanek & Colbert 2008), plus their bias of one level.
PRISM_FN float sampleLod(float pdf, uint count, float size) {
  float omegaS = 1.0f / (float(count) * pdf);
  float omegaP = float(4.0 * PRISM_PI) / (6.0f * size * size);
  return max(0.5f * log2(omegaS / omegaP) + 1.0f, 0.0f);
}

#ifdef __cplusplus
}  // namespace prism::gpu
#endif
#endif
