#include "passes/environment_sampler.h"

#include <algorithm>
#include <cmath>

namespace prism {

std::vector<gpu::GpuEnvSample> environmentSamplingTable(const CubeImage& cube) {
  const uint32_t n = cube.size;
  const size_t count = size_t(6) * n * n;
  std::vector<double> y(count, 0.0);
  forEachCubeTexel(n, [&](uint32_t face, uint32_t i, uint32_t j) {
    const ImageData& f = cube.faces[face];
    const double v = 0.2126 * f.at(i, j, 0) + 0.7152 * f.at(i, j, 1) + 0.0722 * f.at(i, j, 2);
    y[(size_t(face) * n + j) * n + i] = std::isfinite(v) && v > 0.0 ? v : 0.0;
  });
  // Each texel's weight is the largest luminance of its 3 x 3 neighbourhood (across the faces'
  // edges as the cube's directions go): the reader's bilinear lookups spread a texel's light
  // over its neighbours, and those must be drawn at least as often as that light asks (a tent's
  // mean instead left a small sun's spread under-drawn: 5.0 % per-pixel error against 2.8 % in
  // ReferenceFindsASmallSunEverywhere).
  std::vector<double> weight(count, 0.0);
  double total = 0.0;
  forEachCubeTexel(n, [&](uint32_t face, uint32_t i, uint32_t j) {
    double most = 0.0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const glm::vec2 st((float(i) + 0.5f + float(di)) / float(n), (float(j) + 0.5f + float(dj)) / float(n));
        const glm::uvec3 t = gpu::cubeTexel(gpu::cubeDirection(face, st), n);
        most = std::max(most, y[(size_t(t.x) * n + t.z) * n + t.y]);
      }
    const size_t k = (size_t(face) * n + j) * n + i;
    weight[k] = most * double(gpu::cubeTexelSolidAngle(i, j, n));
    total += weight[k];
  });
  if (!(total > 0.0) || !std::isfinite(total)) return {};
  std::vector<gpu::GpuEnvSample> table(count);
  double rowsSoFar = 0.0;
  for (size_t row = 0; row < size_t(6) * n; ++row) {
    double rowWeight = 0.0;
    for (uint32_t i = 0; i < n; ++i) rowWeight += weight[row * n + i];
    double soFar = 0.0;
    for (uint32_t i = 0; i < n; ++i) {
      const size_t k = row * n + i;
      soFar += weight[k];
      table[k].pdf = float(weight[k] / total);
      // A row without light is never drawn; its texels' distribution is uniform all the same.
      table[k].cdf = i + 1 == n ? 1.0f : float(rowWeight > 0.0 ? soFar / rowWeight : double(i + 1) / n);
    }
    rowsSoFar += rowWeight;
    table[row].rowCdf = row + 1 == size_t(6) * n ? 1.0f : float(rowsSoFar / total);
  }
  return table;
}

std::vector<double> drawProbabilities(const std::vector<gpu::GpuEnvSample>& table) {
  const size_t count = table.size();
  const size_t n = size_t(std::lround(std::sqrt(double(count) / 6.0)));
  std::vector<double> p(count, 0.0);
  for (size_t row = 0; row < 6 * n; ++row) {
    const double rowP = double(table[row].rowCdf) - (row > 0 ? double(table[row - 1].rowCdf) : 0.0);
    for (size_t i = 0; i < n; ++i) {
      const size_t k = row * n + i;
      p[k] = rowP * (double(table[k].cdf) - (i > 0 ? double(table[k - 1].cdf) : 0.0));
    }
  }
  return p;
}

}  // namespace prism
