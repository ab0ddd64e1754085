#include "io/cube_sampling.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "cube_map.h"

namespace prism {

namespace {

void checkCube(const CubeImage& cube) {
  if (cube.size == 0) throw Error("sampleCube: empty cube");
  const size_t n = cube.size;
  for (int f = 0; f < 6; ++f) {
    const ImageData& face = cube.faces[f];
    if (face.width != n || face.height != n || face.channels != 4 || face.pixels.size() != n * n * 4)
      throw Error("sampleCube: face " + std::to_string(f) + " is not " + std::to_string(n) + " x " +
                  std::to_string(n) + " RGBA");
  }
}

glm::vec4 texel(const ImageData& img, int i, int j) {
  const float* p = &img.pixels[(size_t(j) * img.width + size_t(i)) * 4];
  return glm::vec4(p[0], p[1], p[2], p[3]);
}

// Texel (i, j) of `face`, where at most one of i, j may lie one step outside [0, N): that tap's
// centre, on the extended face plane, is re-projected onto the neighbouring face.
glm::vec4 edgeTexel(const CubeImage& cube, uint32_t face, int i, int j) {
  const int n = int(cube.size);
  if (i >= 0 && i < n && j >= 0 && j < n) return texel(cube.faces[face], i, j);
  glm::vec3 d = gpu::cubeDirection(face, (glm::vec2(float(i), float(j)) + 0.5f) / float(n));
  uint32_t f2 = gpu::cubeFace(d);
  glm::vec2 st = gpu::cubeFaceST(d, f2) * float(n);
  int i2 = std::clamp(int(std::floor(st.x)), 0, n - 1);
  int j2 = std::clamp(int(std::floor(st.y)), 0, n - 1);
  return texel(cube.faces[f2], i2, j2);
}

}  // namespace


glm::vec4 sampleCube(const CubeImage& cube, glm::vec3 dir) {
  checkCube(cube);
  if (!std::isfinite(dir.x) || !std::isfinite(dir.y) || !std::isfinite(dir.z) || dir == glm::vec3(0.0f))
    throw Error("sampleCube: direction must be finite and non-zero");
  const int n = int(cube.size);
  const uint32_t face = gpu::cubeFace(dir);
  // |sc| <= |ma|, so st is in [0, 1] and the taps are at most one texel outside the face.
  glm::vec2 x = gpu::cubeFaceST(dir, face) * float(n) - 0.5f;
  glm::vec2 x0 = glm::floor(x);
  glm::vec2 w = x - x0;
  const int i0 = int(x0.x), j0 = int(x0.y);
  auto tap = [&](int i, int j) {
    bool offI = i < 0 || i >= n, offJ = j < 0 || j >= n;
    if (!(offI && offJ)) return edgeTexel(cube, face, i, j);
    // Beyond a corner there is no texel: take the mean of the three that meet there.
    int ic = std::clamp(i, 0, n - 1), jc = std::clamp(j, 0, n - 1);
    return (edgeTexel(cube, face, ic, jc) + edgeTexel(cube, face, i, jc) + edgeTexel(cube, face, ic, j)) / 3.0f;
  };
  glm::vec4 top = tap(i0, j0) * (1.0f - w.x) + tap(i0 + 1, j0) * w.x;
  glm::vec4 bottom = tap(i0, j0 + 1) * (1.0f - w.x) + tap(i0 + 1, j0 + 1) * w.x;
  return top * (1.0f - w.y) + bottom * w.y;
}

CubeImage cubeFromLatLong(const ImageData& ll, uint32_t n) {
  if (ll.width == 0 || ll.height == 0 || ll.channels == 0 ||
      ll.pixels.size() != size_t(ll.width) * ll.height * ll.channels)
    throw Error("cubeFromLatLong: empty or inconsistent lat-long image");
  CubeImage cube = makeCube(n);
  const int w = int(ll.width), h = int(ll.height);
  auto pixel = [&](int x, int y) {
    x = ((x % w) + w) % w;  // longitude wraps
    y = std::clamp(y, 0, h - 1);
    const float* p = &ll.pixels[(size_t(y) * ll.width + size_t(x)) * ll.channels];
    if (ll.channels < 3) return glm::vec4(p[0], p[0], p[0], 1.0f);  // grey (and grey + alpha) replicated
    return glm::vec4(p[0], p[1], p[2], ll.channels == 4 ? p[3] : 1.0f);
  };
  forEachCubeTexel(n, [&](uint32_t f, uint32_t i, uint32_t j) {
        glm::vec3 d = gpu::cubeDirection(f, (glm::vec2(float(i), float(j)) + 0.5f) / float(n));
        glm::vec2 p = gpu::latLongUV(d) * glm::vec2(float(w), float(h)) - 0.5f;
        glm::vec2 p0 = glm::floor(p), t = p - p0;
        int x = int(p0.x), y = int(p0.y);
        glm::vec4 v = (pixel(x, y) * (1.0f - t.x) + pixel(x + 1, y) * t.x) * (1.0f - t.y) +
                      (pixel(x, y + 1) * (1.0f - t.x) + pixel(x + 1, y + 1) * t.x) * t.y;
        float* out = &cube.faces[f].pixels[(size_t(j) * n + i) * 4];
        for (int c = 0; c < 4; ++c) out[c] = v[c];
      });
  return cube;
}


}  // namespace prism
