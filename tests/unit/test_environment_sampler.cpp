// The reference renderer's table for drawing directions of the environment (environment_sampler.h):
// its cumulative distributions draw each texel with exactly its probability, and that probability follows the
// light (luminance x solid angle, widened to the neighbours a bilinear lookup spreads a texel into).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "passes/environment_sampler.h"

namespace {

prism::CubeImage cubeOf(uint32_t n, float value) {
  prism::CubeImage c = prism::makeCube(n);
  for (prism::ImageData& f : c.faces)
    for (size_t k = 0; k < f.pixels.size(); ++k) f.pixels[k] = k % 4 == 3 ? 1.0f : value;
  return c;
}

void setTexel(prism::CubeImage& c, uint32_t face, uint32_t i, uint32_t j, glm::vec3 rgb) {
  for (uint32_t ch = 0; ch < 3; ++ch) c.faces[face].at(i, j, ch) = rgb[ch];
}

}  // namespace

TEST(EnvironmentSampler, DistributionsDrawEachTexelWithItsProbability) {
  // Random light over a 16^2 cube with a sun texel 10^5 brighter: what the row and texel
  // distributions draw equals the table's pdf, which sums to 1; both end at exactly 1.
  const uint32_t n = 16;
  prism::CubeImage c = cubeOf(n, 0.0f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  prism::forEachCubeTexel(n, [&](uint32_t f, uint32_t i, uint32_t j) { setTexel(c, f, i, j, {u(rng), u(rng), u(rng)}); });
  setTexel(c, 2, 5, 9, glm::vec3(1e5f));
  const std::vector<prism::gpu::GpuEnvSample> table = prism::environmentSamplingTable(c);
  ASSERT_EQ(table.size(), size_t(6) * n * n);
  const std::vector<double> drawn = prism::drawProbabilities(table);
  double sum = 0.0;
  for (size_t k = 0; k < table.size(); ++k) {
    EXPECT_NEAR(drawn[k], table[k].pdf, 1e-6 + 1e-5 * table[k].pdf) << "texel " << k;
    if (k > 0 && k % n != 0) EXPECT_GE(table[k].cdf, table[k - 1].cdf);
    if (k % n == n - 1) EXPECT_EQ(table[k].cdf, 1.0f);
    sum += table[k].pdf;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_EQ(table[6 * n - 1].rowCdf, 1.0f);
}

TEST(EnvironmentSampler, ProbabilityFollowsTheLightAndItsNeighbours) {
  // Black but for one texel: it and its eight neighbours (those across the face's edge too) share
  // the probability in proportion to their solid angles; nothing else is drawn.
  const uint32_t n = 8;
  prism::CubeImage c = cubeOf(n, 0.0f);
  setTexel(c, 4, 0, 3, glm::vec3(7.0f));  // on +Z's left edge: three of its neighbours lie on face 1 (-X)
  const std::vector<prism::gpu::GpuEnvSample> table = prism::environmentSamplingTable(c);
  ASSERT_EQ(table.size(), size_t(6) * n * n);
  double omega = 0.0;
  size_t drawnTexels = 0, otherFace = 0;
  for (size_t k = 0; k < table.size(); ++k) {
    if (table[k].pdf == 0.0f) continue;
    ++drawnTexels;
    const uint32_t face = uint32_t(k / (n * n)), j = uint32_t(k / n % n), i = uint32_t(k % n);
    omega += prism::gpu::cubeTexelSolidAngle(i, j, n);
    if (face != 4) {
      ++otherFace;
      EXPECT_EQ(face, 1u);
      EXPECT_EQ(i, n - 1);  // -X's column at z = +1
    }
  }
  EXPECT_EQ(drawnTexels, 9u);
  EXPECT_EQ(otherFace, 3u);
  for (size_t k = 0; k < table.size(); ++k) {
    if (table[k].pdf == 0.0f) continue;
    const uint32_t j = uint32_t(k / n % n), i = uint32_t(k % n);
    EXPECT_NEAR(table[k].pdf, prism::gpu::cubeTexelSolidAngle(i, j, n) / omega, 1e-6);
  }
  // No light at all: no table (the reference then samples only the BRDF).
  EXPECT_TRUE(prism::environmentSamplingTable(cubeOf(n, 0.0f)).empty());
  EXPECT_TRUE(prism::environmentSamplingTable(cubeOf(n, -1.0f)).empty());
}
