// Host cube maps: exact texel centres, seamless bilinear filtering across edges and corners, and
// building a cube from a lat-long image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cube_map.h"
#include "io/cube_sampling.h"
#include "base/error.h"

using glm::vec2;
using glm::vec3;
using glm::vec4;

namespace {

vec3 centreDir(uint32_t face, uint32_t i, uint32_t j, uint32_t n) {
  return prism::gpu::cubeDirection(face, (vec2(float(i), float(j)) + 0.5f) / float(n));
}

void setTexel(prism::CubeImage& cube, uint32_t f, uint32_t i, uint32_t j, vec4 v) {
  for (uint32_t c = 0; c < 4; ++c) cube.faces[f].at(i, j, c) = v[c];
}

vec4 getTexel(const prism::CubeImage& cube, uint32_t f, uint32_t i, uint32_t j) {
  const prism::ImageData& img = cube.faces[f];
  return vec4(img.at(i, j, 0), img.at(i, j, 1), img.at(i, j, 2), img.at(i, j, 3));
}

// A smooth function of direction, different per channel: each is dot(normalize(d), a_c) + b_c.
vec4 smooth(vec3 d) {
  vec3 u = glm::normalize(d);
  return vec4(glm::dot(u, vec3(0.8f, -0.3f, 0.5f)) + 1.0f, glm::dot(u, vec3(-0.2f, 0.9f, 0.4f)) + 2.0f,
              glm::dot(u, vec3(0.3f, 0.2f, -1.0f)) + 1.5f, 1.0f);
}

prism::CubeImage smoothCube(uint32_t n) {
  prism::CubeImage cube = prism::makeCube(n);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) setTexel(cube, f, i, j, smooth(centreDir(f, i, j, n)));
  return cube;
}

float maxAbs(vec4 v) {
  vec4 a = glm::abs(v);
  return glm::max(glm::max(a.x, a.y), glm::max(a.z, a.w));
}

// The largest difference between two texels that are neighbours within a face (for n == 1, between
// the texels of adjacent faces): one step of the cube's own resolution.
float neighbourStep(const prism::CubeImage& cube) {
  const uint32_t n = cube.size;
  float step = 0.0f;
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        if (i + 1 < n) step = std::max(step, maxAbs(getTexel(cube, f, i + 1, j) - getTexel(cube, f, i, j)));
        if (j + 1 < n) step = std::max(step, maxAbs(getTexel(cube, f, i, j + 1) - getTexel(cube, f, i, j)));
      }
  if (n == 1)
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t g = 0; g < 6; ++g)
        if (f / 2 != g / 2) step = std::max(step, maxAbs(getTexel(cube, f, 0, 0) - getTexel(cube, g, 0, 0)));
  return step;
}

}  // namespace

TEST(CubeImage, MakeCubeIsBlank) {
  prism::CubeImage cube = prism::makeCube(3);
  EXPECT_EQ(cube.size, 3u);
  for (const prism::ImageData& face : cube.faces) {
    EXPECT_EQ(face.width, 3u);
    EXPECT_EQ(face.height, 3u);
    EXPECT_EQ(face.channels, 4u);
    ASSERT_EQ(face.pixels.size(), 36u);
    for (float v : face.pixels) EXPECT_EQ(v, 0.0f);
  }
  EXPECT_THROW(prism::makeCube(0), prism::Error);
}

// At a texel's centre direction the bilinear weights are (1, 0): the texel itself. For power-of-two
// sizes every step (st, st·N − ½) is exact in float, so the result is bit-exact; for other sizes and
// for normalized directions it is within a few ulps of the weights.
TEST(CubeImage, TexelCentreReturnsTheTexel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  for (uint32_t n : {1u, 2u, 3u, 4u, 5u, 8u, 16u}) {
    prism::CubeImage cube = prism::makeCube(n);
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) setTexel(cube, f, i, j, vec4(uni(rng), uni(rng), uni(rng), uni(rng)));
    const bool pow2 = (n & (n - 1)) == 0;
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
          vec3 d = centreDir(f, i, j, n);
          vec4 want = getTexel(cube, f, i, j);
          vec4 got = prism::sampleCube(cube, d);
          vec4 scaled = prism::sampleCube(cube, 3.7f * glm::normalize(d));  // any length
          for (int c = 0; c < 4; ++c) {
            if (pow2) EXPECT_EQ(got[c], want[c]) << "n " << n << " face " << f << " texel " << i << "," << j;
            else EXPECT_NEAR(got[c], want[c], 1e-5f) << "n " << n << " face " << f << " texel " << i << "," << j;
            EXPECT_NEAR(scaled[c], want[c], 1e-5f) << "n " << n << " face " << f << " texel " << i << "," << j;
          }
        }
  }
}

TEST(CubeImage, ConstantCubeStaysConstantEverywhere) {
  const vec4 c(0.25f, 0.5f, 2.0f, 1.0f);
  std::mt19937 rng(11);
  std::normal_distribution<float> gauss;
  for (uint32_t n : {1u, 2u, 5u, 8u}) {
    prism::CubeImage cube = prism::makeCube(n);
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) setTexel(cube, f, i, j, c);
    std::vector<vec3> dirs = {{1, 1, 1}, {-1, 1, -1}, {1, -1, 0}, {0, 0, -1}, {1, 0, 0}, {1, 1, 0.5f}, {-1e-3f, 1, 1}};
    for (int k = 0; k < 2000; ++k) dirs.push_back(vec3(gauss(rng), gauss(rng), gauss(rng)));
    for (vec3 d : dirs) {
      vec4 got = prism::sampleCube(cube, d);
      for (int ch = 0; ch < 4; ++ch)
        EXPECT_NEAR(got[ch], c[ch], 1e-6f * c[ch]) << n << " " << d.x << "," << d.y << "," << d.z;
    }
  }
}

// Points just either side of every face edge (the outside one is on the neighbouring face, reached
// through the extended face plane) must sample almost the same value. Moving 2·eps (in st units,
// eps = 1e-4) changes a continuous bilinear sample by at most ~2·eps·N neighbour steps; a seam (a
// clamp-to-edge sampler, a tap taken from the wrong texel) differs by about one step. The bound,
// 0.02 of a step, separates the two at every size tested.
TEST(CubeImage, SmoothFunctionIsContinuousAcrossEdges) {
  const float eps = 1e-4f;
  for (uint32_t n : {1u, 2u, 3u, 4u, 16u, 64u}) {
    prism::CubeImage cube = smoothCube(n);
    const float bound = 0.02f * neighbourStep(cube);
    ASSERT_GT(bound, 0.0f);
    for (uint32_t f = 0; f < 6; ++f)
      for (int edge = 0; edge < 4; ++edge)
        for (int k = 0; k <= 64; ++k) {
          float t = eps + (1.0f - 2.0f * eps) * float(k) / 64.0f;  // along the edge, corners included
          vec2 in, out;
          if (edge == 0) in = {eps, t}, out = {-eps, t};
          else if (edge == 1) in = {1 - eps, t}, out = {1 + eps, t};
          else if (edge == 2) in = {t, eps}, out = {t, -eps};
          else in = {t, 1 - eps}, out = {t, 1 + eps};
          vec3 dOut = prism::gpu::cubeDirection(f, out);
          ASSERT_NE(prism::gpu::cubeFace(dOut), f);  // really on the neighbour
          vec4 inside = prism::sampleCube(cube, prism::gpu::cubeDirection(f, in));
          float diff = maxAbs(inside - prism::sampleCube(cube, dOut));
          EXPECT_LE(diff, bound) << "n " << n << " face " << f << " edge " << edge << " t " << t;
        }
  }
}

// At each of the 8 corners, the three faces' samples just inside the corner agree (a tap beyond a
// corner is the mean of the three texels that meet there, so all three faces see the same value at
// the corner point). Same bound and reasoning as for edges.
TEST(CubeImage, SmoothFunctionIsContinuousAtCorners) {
  const float eps = 1e-4f;
  for (uint32_t n : {1u, 2u, 3u, 16u}) {
    prism::CubeImage cube = smoothCube(n);
    const float bound = 0.02f * neighbourStep(cube);
    for (int corner = 0; corner < 8; ++corner) {
      vec3 c(corner & 1 ? 1.0f : -1.0f, corner & 2 ? 1.0f : -1.0f, corner & 4 ? 1.0f : -1.0f);
      // Just inside the corner on each of the three faces: shrink the two minor components.
      vec3 onX(c.x, c.y * (1 - eps), c.z * (1 - eps)), onY(c.x * (1 - eps), c.y, c.z * (1 - eps)),
          onZ(c.x * (1 - eps), c.y * (1 - eps), c.z);
      ASSERT_EQ(prism::gpu::cubeFace(onX) / 2, 0u);
      ASSERT_EQ(prism::gpu::cubeFace(onY) / 2, 1u);
      ASSERT_EQ(prism::gpu::cubeFace(onZ) / 2, 2u);
      vec4 sx = prism::sampleCube(cube, onX), sy = prism::sampleCube(cube, onY), sz = prism::sampleCube(cube, onZ);
      EXPECT_LE(maxAbs(sx - sy), bound) << "n " << n << " corner " << corner;
      EXPECT_LE(maxAbs(sy - sz), bound) << "n " << n << " corner " << corner;
      EXPECT_LE(maxAbs(sx - sz), bound) << "n " << n << " corner " << corner;
      EXPECT_LE(maxAbs(prism::sampleCube(cube, c) - sz), bound) << "n " << n << " corner " << corner;  // the tie
    }
  }
}

// Away from the texel centres bilinear filtering is an approximation. For dot(normalize(d), a) + b
// with |a| <= 1.05, inside a face the error is below (2/N)²/8 · max|f''| <= 2/N² (f'' <= ~4 on the
// face plane). Near an edge half the weight is on the neighbour's texel in the same row, which lies
// up to 1/(N−1) (plane units) further along the edge than the tap (the GPU does the same), adding up
// to ½ · 1/(N−1) · |∂f| <= 0.3/N. N = 32: 0.011 (measured 0.007); a clamp-to-edge sampler errs by
// ~0.02 at the edges.
TEST(CubeImage, BilinearSampleFollowsSmoothFunction) {
  const uint32_t n = 32;
  prism::CubeImage cube = smoothCube(n);
  std::mt19937 rng(3);
  std::normal_distribution<float> gauss;
  float worst = 0.0f;
  for (int k = 0; k < 20000; ++k) {
    vec3 d(gauss(rng), gauss(rng), gauss(rng));
    worst = std::max(worst, maxAbs(prism::sampleCube(cube, d) - smooth(d)));
  }
  EXPECT_LT(worst, 0.3f / float(n) + 2.0f / float(n * n));
  EXPECT_GT(worst, 0.0f);
}

TEST(CubeImage, SampleRejectsBadInput) {
  prism::CubeImage cube = prism::makeCube(2);
  EXPECT_THROW(prism::sampleCube(cube, vec3(0.0f)), prism::Error);
  EXPECT_THROW(prism::sampleCube(cube, vec3(NAN, 0.0f, 1.0f)), prism::Error);
  EXPECT_THROW(prism::sampleCube(cube, vec3(INFINITY, 0.0f, 1.0f)), prism::Error);
  EXPECT_THROW(prism::sampleCube(prism::CubeImage{}, vec3(1.0f)), prism::Error);
  prism::CubeImage broken = cube;
  broken.faces[3].pixels.pop_back();
  EXPECT_THROW(prism::sampleCube(broken, vec3(1.0f)), prism::Error);
}

// A lat-long image whose pixels hold their own (pixel-centre) direction gives a cube whose texels
// hold theirs: the axes and the lat-long convention (u = 0 at longitude +pi, +Z at the centre, +Y
// on top) agree with cube_map.h. Error: bilinear interpolation of a unit vector over a pixel
// (2pi/128 ≈ 0.05 rad wide): h²/8 ≈ 3e-4, larger in longitude near the poles, where the rows
// shrink; 5e-3 covers both, and a flipped or swapped axis would be off by ~1.
TEST(CubeImage, FromLatLongKeepsDirections) {
  prism::ImageData ll;
  ll.width = 128;
  ll.height = 64;
  ll.channels = 3;
  ll.pixels.resize(size_t(ll.width) * ll.height * 3);
  for (uint32_t y = 0; y < ll.height; ++y)
    for (uint32_t x = 0; x < ll.width; ++x) {
      vec2 uv = (vec2(float(x), float(y)) + 0.5f) / vec2(float(ll.width), float(ll.height));
      vec3 d = prism::gpu::latLongDirection(uv);
      for (uint32_t c = 0; c < 3; ++c) ll.at(x, y, c) = d[c];
    }
  const uint32_t n = 16;
  prism::CubeImage cube = prism::cubeFromLatLong(ll, n);
  ASSERT_EQ(cube.size, n);
  float worst = 0.0f;
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        vec4 t = getTexel(cube, f, i, j);
        EXPECT_EQ(t.a, 1.0f);
        vec3 want = glm::normalize(centreDir(f, i, j, n));
        worst = std::max(worst, glm::length(vec3(t) - want));
      }
  EXPECT_LT(worst, 5e-3f);
  EXPECT_THROW(prism::cubeFromLatLong(prism::ImageData{}, 4), prism::Error);
  EXPECT_THROW(prism::cubeFromLatLong(ll, 0), prism::Error);
}
