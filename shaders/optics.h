// Reflection, refraction and Fresnel for dielectric interfaces, shared by C++ (glm: tests, the
// CPU side) and GLSL (shading). Conventions (docs/CONVENTIONS.md): I is the incident direction
// (towards the surface), N the surface normal on the side I comes from (dot(I, N) <= 0), and
// eta = n_i / n_t, the index of the medium I travels in over the index of the medium it enters
// (GLSL's refract convention; the lecture's (docs/CONVENTIONS.md, *Sources*) ratio of speeds c_t / c_i is the same number).
#ifndef PRISM_OPTICS_H
#define PRISM_OPTICS_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace prism::gpu {
using namespace glm;
#define PRISM_FN inline
#else
#define PRISM_FN
#endif

// The shading normal for an interpolated normal N (any length, even zero) seen from V (unit,
// towards the viewer): N normalized and, where it faces away (N.V < 1e-4: silhouettes of smooth
// meshes, where interpolation tilts normals past the horizon), bent towards V until N.V is 1e-4
// before the last normalization: no black rims, no reflection into the surface. A zero N gives V.
PRISM_FN vec3 facingNormal(vec3 N, vec3 V) {
  float len = length(N);
  N = len > 0.0f ? N / len : V;
  float NdotV = dot(N, V);
  if (NdotV < 1e-4f) N = normalize(N + (1e-4f - NdotV) * V);
  return N;
}

// Mirror direction R = I - 2 (N.I) N, i.e. the lecture's R = 2 (N.V) N - V with V = -I.
PRISM_FN vec3 reflectDir(vec3 I, vec3 N) { return I - 2.0f * dot(N, I) * N; }

// cos(theta_t)^2 from Snell's law for cos(theta_i) = cosI >= 0; negative means total internal
// reflection (no transmitted ray).
PRISM_FN float cosTransmittedSquared(float cosI, float eta) { return 1.0f - eta * eta * (1.0f - cosI * cosI); }

// Snell's law: the refracted direction for unit I and N, or the zero vector under total internal
// reflection (exactly as GLSL's refract). Callers test for TIR with totalInternalReflection().
PRISM_FN vec3 refractDir(vec3 I, vec3 N, float eta) {
  float cosI = -dot(N, I);
  float k = cosTransmittedSquared(cosI, eta);
  if (k < 0.0f) return vec3(0.0f);
  return eta * I + (eta * cosI - sqrt(k)) * N;
}

PRISM_FN bool totalInternalReflection(float cosI, float eta) { return cosTransmittedSquared(cosI, eta) < 0.0f; }

// Exact unpolarized Fresnel reflectance of a dielectric interface (the mean of the s and p
// reflectances), cosI = cos(theta_i) in [0, 1]. 1 under total internal reflection and at grazing
// incidence; ((1 - eta) / (1 + eta))^2 at normal incidence; 0 for eta = 1.
PRISM_FN float fresnelDielectric(float cosI, float eta) {
  cosI = clamp(cosI, 0.0f, 1.0f);
  float k = cosTransmittedSquared(cosI, eta);
  if (k <= 0.0f) return 1.0f;
  float cosT = sqrt(k);
  // With eta = n_i / n_t: rs = (eta cosI - cosT) / (eta cosI + cosT), rp = (cosI - eta cosT) / (cosI + eta cosT).
  float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
  float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

// Schlick's approximation of the same, with the cosine on the denser side (so that it also knows
// about total internal reflection when leaving a medium).
PRISM_FN float fresnelSchlickDielectric(float cosI, float eta) {
  float f0 = (1.0f - eta) / (1.0f + eta);
  f0 *= f0;
  float c = clamp(cosI, 0.0f, 1.0f);
  if (eta > 1.0f) {  // leaving the denser medium: use the transmitted angle, TIR above the critical angle
    float k = cosTransmittedSquared(c, eta);
    if (k <= 0.0f) return 1.0f;
    c = sqrt(k);
  }
  float m = 1.0f - c;
  float m2 = m * m;
  return f0 + (1.0f - f0) * m2 * m2 * m;
}

#ifdef __cplusplus
}  // namespace prism::gpu
#endif
#endif
