// Direction <-> cube face/texel and direction <-> lat-long, shared by C++ (glm) and GLSL so the CPU
// reference, the tests and the shaders use the same code. Conventions: docs/CONVENTIONS.md.
// Faces are numbered as Vulkan cube layers: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z.
#ifndef PRISM_CUBE_MAP_H
#define PRISM_CUBE_MAP_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstdint>
namespace prism::gpu {
using namespace glm;
using uint = std::uint32_t;
#define PRISM_FN inline
#else
#define PRISM_FN
#endif

#define PRISM_PI 3.14159265358979323846

// The face the Vulkan sampler picks for direction d (spec table "Cube map face selection"): the
// major axis, ties broken z > y > x (what lavapipe does). The zero vector gives +Z. A NaN component
// makes every comparison false; such a d gives face 1 (-X) here: cubeTexel sanitizes first.
PRISM_FN uint cubeFace(vec3 d) {
  vec3 a = abs(d);
  if (a.z >= a.y && a.z >= a.x) return d.z >= 0.0 ? 4u : 5u;
  if (a.y >= a.x) return d.y >= 0.0 ? 2u : 3u;
  return d.x >= 0.0 ? 0u : 1u;
}

// A direction every cube function is defined for, from any d: NaN and denormal components become 0
// (GPUs flush denormals; the CPU does the same here so that both agree), infinite components +-1
// with the finite ones 0 (the limit of d / |d|), and the zero vector +Z (the face the table gives
// it). Finite, non-denormal, non-zero directions are returned unchanged.
PRISM_FN vec3 cubeSafeDirection(vec3 d) {
  bvec3 inf = isinf(d);
  if (any(inf)) d = mix(vec3(0.0f), sign(d), inf);
  d = mix(d, vec3(0.0f), isnan(d));
  d = mix(d, vec3(0.0f), lessThan(abs(d), vec3(1.17549435e-38f)));
  if (d == vec3(0.0f)) d = vec3(0.0f, 0.0f, 1.0f);
  return d;
}

// (s, t) in [0, 1] on face `face` for direction d, as the spec: s = (sc / |ma| + 1) / 2, t likewise;
// t grows downwards on the face image (row 0 is the top row of the layer).
PRISM_FN vec2 cubeFaceST(vec3 d, uint face) {
  float sc, tc, ma;
  if (face == 0u)      { sc = -d.z; tc = -d.y; ma = d.x; }
  else if (face == 1u) { sc = d.z;  tc = -d.y; ma = -d.x; }
  else if (face == 2u) { sc = d.x;  tc = d.z;  ma = d.y; }
  else if (face == 3u) { sc = d.x;  tc = -d.z; ma = -d.y; }
  else if (face == 4u) { sc = d.x;  tc = -d.y; ma = d.z; }
  else                 { sc = -d.x; tc = -d.y; ma = -d.z; }
  return vec2(0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0));
}

// The texel (face, i, j) of an n x n cube that direction d points into, for every d (see
// cubeSafeDirection: the zero vector and NaN give the centre texel of +Z); always in range: a
// direction on a face's far edge (s or t = 1) gives the edge texel.
PRISM_FN uvec3 cubeTexel(vec3 d, uint n) {
  d = cubeSafeDirection(d);
  uint face = cubeFace(d);
  vec2 st = cubeFaceST(d, face) * float(n);
  ivec2 ij = clamp(ivec2(floor(st)), ivec2(0), ivec2(int(n) - 1));
  return uvec3(face, uint(ij.x), uint(ij.y));
}

// Where texel (i, j) of an n x n face lies, as cubeDirection's (s, t): its centre, (i + 0.5) / n
// (PRISM_GRID_CENTRES: Vulkan's texels, what a sampler reads), or OpenEXR's cube layout, whose edge
// pixels lie on the cube's edges, i / (n - 1) (PRISM_GRID_EDGES: Imf::CubeMap::direction; the face's
// centre for n = 1). The edge grid's positions are symmetric under the flips and the transposition
// that take a Vulkan face to OpenEXR's, so the same n x n positions serve both layouts.
#define PRISM_GRID_CENTRES 0u
#define PRISM_GRID_EDGES 1u
PRISM_FN vec2 gridST(uvec2 texel, uint n, uint grid) {
  if (grid == PRISM_GRID_EDGES) return n > 1u ? vec2(texel) / float(n - 1u) : vec2(0.5f);
  return (vec2(texel) + vec2(0.5f)) / float(n);
}

// The (unnormalized) direction through point (s, t) in [0, 1] of face `face`: the inverse of
// cubeFaceST. For texel (i, j) of an N x N face use st = (vec2(i, j) + 0.5) / N.
PRISM_FN vec3 cubeDirection(uint face, vec2 st) {
  float sc = 2.0 * st.x - 1.0;
  float tc = 2.0 * st.y - 1.0;
  if (face == 0u) return vec3(1.0, -tc, -sc);
  if (face == 1u) return vec3(-1.0, -tc, sc);
  if (face == 2u) return vec3(sc, 1.0, tc);
  if (face == 3u) return vec3(sc, -1.0, -tc);
  if (face == 4u) return vec3(sc, -tc, 1.0);
  return vec3(-sc, -tc, -1.0);
}

// The angular radius of a texel of an n x n face whose centre lies at p on the face plane, from
// il = 1 / |p|: half its diagonal as seen (tangential extent 1 / (n |p|), radial 1 / (n |p|^2)),
// with 5 % to spare; at most 1.05 sqrt(2) / n (il = 1, the face's centre).
PRISM_FN float cubeTexelRadius(float il, uint n) { return 1.05f * il * sqrt(1.0f + il * il) / float(n); }

// Exact solid angle of texel (i, j) of an n x n face: with the texel's corners (x0, y0), (x1, y1)
// on the face plane at distance 1 and f(x, y) = atan(x y, sqrt(x^2 + y^2 + 1)),
// omega = f(x0, y0) - f(x0, y1) - f(x1, y0) + f(x1, y1). The six faces sum to 4 pi.
PRISM_FN float cubeCornerArea(float x, float y) { return atan(x * y, sqrt(x * x + y * y + 1.0f)); }
PRISM_FN float cubeTexelSolidAngle(uint i, uint j, uint n) {
  float x0 = 2.0f * float(i) / float(n) - 1.0f, x1 = 2.0f * float(i + 1u) / float(n) - 1.0f;
  float y0 = 2.0f * float(j) / float(n) - 1.0f, y1 = 2.0f * float(j + 1u) / float(n) - 1.0f;
  return cubeCornerArea(x0, y0) - cubeCornerArea(x0, y1) - cubeCornerArea(x1, y0) + cubeCornerArea(x1, y1);
}

// Lat-long (equirectangular) as OpenEXR's ImfEnvmap.h: u = 0 is longitude +pi, u = 1 is -pi,
// longitude 0 is +Z and +pi/2 is +X; v = 0 (top row) is +Y. d need not be normalized.
PRISM_FN vec2 latLongUV(vec3 d) {
  float r = length(d);
  float lon = atan(d.x, d.z);
  float lat = asin(clamp(d.y / r, -1.0f, 1.0f));
  return vec2(0.5 - lon / float(2.0 * PRISM_PI), 0.5 - lat / float(PRISM_PI));
}

PRISM_FN vec3 latLongDirection(vec2 uv) {
  float lon = float(PRISM_PI) * (1.0 - 2.0 * uv.x);
  float lat = float(PRISM_PI) * (0.5 - uv.y);
  return vec3(sin(lon) * cos(lat), sin(lat), cos(lon) * cos(lat));
}

#ifdef __cplusplus
}  // namespace prism::gpu
#endif
#endif
