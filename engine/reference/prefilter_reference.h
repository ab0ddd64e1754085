// CPU reference integrators in double precision: the ground truth the tests and the benchmark hold
// the GPU prefilter to. Brute force on purpose: every sum runs over every source texel, no sampling,
// no lobe cut-off, so nothing here shares an approximation with the GPU code it checks.
//
// An environment is a list of texels, each a direction (its centre), the exact solid angle it covers
// and its radiance (piecewise constant). Integrals are the quadrature Σ f(dir)·Ω over that list.
// Directions follow docs/CONVENTIONS.md (world +Y up; cube faces in Vulkan layer order; lat-long as
// OpenEXR), through the same tables as shaders/cube_map.h, evaluated in double.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "io/cube_sampling.h"
#include "io/image_io.h"

namespace prism::reference {

struct EnvTexel {
  glm::dvec3 dir;       // unit vector through the texel centre
  double solidAngle;    // steradians, exact for the texel's area
  glm::dvec3 radiance;  // rgb; non-finite input is stored as 0 (see nonFinite)
};

struct Environment {
  std::vector<EnvTexel> texels;
  // Texels whose rgb held a NaN or an infinity: their whole rgb is taken as 0 (not per channel, and
  // +Inf is not clamped), so nothing non-finite ever reaches a sum. Alpha is ignored.
  size_t nonFinite = 0;
};

// Every texel of a cube (rgb of 3- or 4-channel faces), centred at cubeDirection(face, ((i,j)+0.5)/N),
// in the order face, row j, column i (texel index (face·N + j)·N + i).
// Solid angle, with the texel's corners (x0,y0),(x1,y1) on the face plane at distance 1 and
// f(x,y) = atan2(x·y, sqrt(x²+y²+1)): Ω = f(x0,y0) − f(x0,y1) − f(x1,y0) + f(x1,y1). The six faces
// sum to 4π (to rounding: the sum telescopes). Throws prism::Error if a face is not size × size.
Environment fromCube(const CubeImage& cube);

// Every pixel of a lat-long image (1, 3 or 4 channels; grey is replicated) at latLongDirection of the
// pixel centre, row-major (index j·W + i). Row j spans latitudes θ0 = π(½ − j/H) down to
// θ1 = π(½ − (j+1)/H), so Ω = (2π/W)·(sin θ0 − sin θ1), which sums to 4π. Throws prism::Error for an
// empty image.
Environment fromLatLong(const ImageData& latlong);

// The radiance of the texel whose centre is nearest `dir` (largest dot product; ties go to the lowest
// index). This is the mirror level (roughness 0). `dir` need not be normalized.
glm::dvec3 nearestRadiance(const Environment& env, glm::dvec3 dir);

// Split-sum prefiltered radiance for N = V = R (Karis 2013):
//   Σ L(l)·D(h)·max(n·l, 0)·Ω  /  Σ D(h)·max(n·l, 0)·Ω,   n = normalize(R), h = normalize(l + n),
// D the GGX / Trowbridge-Reitz NDF with α = roughness² (roughness is perceptual roughness).
// With N = V the pdf of GGX importance sampling, D(h)(n·h)/(4 v·h), reduces to D(h)/4, so this is the
// exact expectation of Karis' estimator. The constant factors of D (α², 1/π) cancel in the ratio and
// are left out; 1 − (n·h)² is computed from |n × l| to keep the peak accurate at tiny roughness.
// roughness == 0 returns nearestRadiance (the mirror level). If the weights sum to zero or overflow
// (roughness so small that α² underflows), it falls back to nearestRadiance as well.
// Caveat: a lobe narrower than a source texel is under-resolved; as roughness → 0 the sum tends to a
// blend of the texels around R weighted ~ 1/angle⁴, which is the nearest texel only where R is close
// to a texel centre. Use a source at least as fine as the lobe for comparisons.
// R need not be normalized (throws prism::Error for a zero or non-finite R, or roughness < 0 or NaN).
glm::dvec3 prefilterGGX(const Environment& env, glm::dvec3 R, double roughness);

// Irradiance E(n) = ∫ L(l)·max(n·l, 0) dl, NOT divided by π (a constant L gives E = π·L; the diffuse
// outgoing radiance is albedo·E/π). The quadrature is renormalized so that the discrete clamped cosine
// integrates to exactly π:  E = π · Σ L·max(n·l,0)·Ω / Σ max(n·l,0)·Ω. This removes the O(1/N²) bias
// of the kernel's own mass (a constant environment is then exact) and changes nothing in the limit.
glm::dvec3 irradiance(const Environment& env, glm::dvec3 n);

// Real spherical harmonics, bands l = 0..2, index k = l² + l + m (m = −l..l):
//   Y00 = ½·√(1/π)                                 (0.282095)
//   Y1−1 = √(3/4π)·y, Y10 = √(3/4π)·z, Y11 = √(3/4π)·x          (0.488603)
//   Y2−2 = √(15/4π)·xy, Y2−1 = √(15/4π)·yz, Y21 = √(15/4π)·xz     (1.092548)
//   Y20 = √(5/16π)·(3z² − 1)                        (0.315392)
//   Y22 = √(15/16π)·(x² − y²)                       (0.546274)
// as Ramamoorthi & Hanrahan 2001, with the exact constants (their six-digit values would leave a
// constant environment off by 2e-7). AXES: (x, y, z) are the plain WORLD axes, so the SH "z" (the
// zonal axis of Y10, Y20) is world +Z, not prism's up axis +Y. Every function here uses that same
// convention, so projection and evaluation agree whatever the scene's up axis.
using SH9 = std::array<glm::dvec3, 9>;

// L_lm = Σ L(l)·Y_lm(l)·Ω.
SH9 projectRadianceSH9(const Environment& env);

// Convolution with the clamped cosine (Funk-Hecke): E_lm = Â_l·L_lm with Â0 = π, Â1 = 2π/3, Â2 = π/4.
// evalSH9 of the result is irradiance in the same units as irradiance() (not divided by π).
SH9 irradianceSH9(const SH9& radiance);

// Σ c_lm·Y_lm(normalize(n)).
glm::dvec3 evalSH9(const SH9& coeffs, glm::dvec3 n);

// W(roughness) = the integral over the sphere of prefilterGGX's weight without the solid angle,
// (α²/d)²·(n·l) for n·l > 0 (α = roughness²): what the weights of a fine enough cube sum to. With
// u = tan²(θ/2), W = 4π α⁴ ∫₀¹ (1 − u) / ((1 + u)(u + α²)²) du, integrated in s = ln(u + α²)
// (Simpson, 4096 steps: smooth in s however small α is). The prefilter divides the exactly
// integrated bright texels by it.
double ggxLobeWeightIntegral(double roughness);

// The engine's roughness per prefiltered level: level / (levelCount − 1), so level 0 is the mirror
// (roughness 0) and the last level roughness 1; levelCount ≤ 1 gives 0. Levels past the end clamp to 1.
double levelRoughness(uint32_t level, uint32_t levelCount);

// The inverse, the LOD the shading pass samples for a roughness: roughness·(levelCount − 1)
// (0 for levelCount ≤ 1).
double roughnessLod(double roughness, uint32_t levelCount);

// The reference for one prefiltered level: prefilterGGX at every texel centre of a size × size cube
// (alpha 1). Texels are independent, so the result does not depend on `threads` (the work is split
// by rows over that many std::threads; 0 is taken as 1).
CubeImage prefilterCube(const Environment& env, uint32_t size, double roughness, unsigned threads = 2);

// Relative RMSE of `test` against `ref` (same face size), solid-angle weighted over the sphere and
// summed over r, g, b (alpha ignored):
//   sqrt( Σ_texels Ω·Σ_c (test_c − ref_c)²  /  Σ_texels Ω·Σ_c ref_c² ).
// A non-finite value in `test` gives +infinity (so a `< tolerance` check fails loudly); throws
// prism::Error if the sizes differ or ref is zero everywhere.
double relativeRMSE(const CubeImage& test, const CubeImage& ref);

// Solid-angle weighted mean rgb over the sphere: Σ Ω·L / Σ Ω (Σ Ω = 4π; non-finite texels count as 0).
glm::dvec3 meanRadiance(const CubeImage& cube);
glm::dvec3 meanRadiance(const Environment& env);

}  // namespace prism::reference
