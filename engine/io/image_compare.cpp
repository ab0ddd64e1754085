#include "io/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.h"

namespace prism {

namespace {
void checkSizes(const ImageData& a, const ImageData& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " against " +
                std::to_string(b.width) + "x" + std::to_string(b.height));
}

std::vector<double> luma(const ImageData& im) {
  std::vector<double> y(size_t(im.width) * im.height);
  for (uint32_t j = 0; j < im.height; ++j)
    for (uint32_t i = 0; i < im.width; ++i) {
      auto c = [&](uint32_t k) { return std::clamp(double(im.at(i, j, std::min(k, im.channels - 1))), 0.0, 1.0); };
      y[size_t(j) * im.width + i] = 0.2126 * c(0) + 0.7152 * c(1) + 0.0722 * c(2);
    }
  return y;
}

double ssim(const ImageData& a, const ImageData& b) {
  const std::vector<double> x = luma(a), y = luma(b);
  const uint32_t w = a.width, h = a.height, win = std::min({8u, w, h}), stride = std::max(1u, win / 2);
  const double c1 = 1e-4, c2 = 9e-4;
  double sum = 0.0;
  size_t windows = 0;
  for (uint32_t j = 0; j + win <= h; j += stride)
    for (uint32_t i = 0; i + win <= w; i += stride) {
      double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
      for (uint32_t v = 0; v < win; ++v)
        for (uint32_t u = 0; u < win; ++u) {
          double p = x[size_t(j + v) * w + i + u], q = y[size_t(j + v) * w + i + u];
          mx += p, my += q, xx += p * p, yy += q * q, xy += p * q;
        }
      double n = double(win) * win;
      mx /= n, my /= n;
      double vx = std::max(0.0, xx / n - mx * mx), vy = std::max(0.0, yy / n - my * my), cxy = xy / n - mx * my;
      sum += ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
      ++windows;
    }
  return windows ? sum / double(windows) : 1.0;
}
}  // namespace

ImageError compareImages(const ImageData& test, const ImageData& reference, double threshold,
                         const std::vector<uint8_t>& mask) {
  checkSizes(test, reference);
  if (!mask.empty() && mask.size() != size_t(test.width) * test.height) throw Error("comparison mask has the wrong size");
  ImageError e;
  e.pixels = 0;
  double se = 0.0, ref2 = 0.0;
  size_t over = 0;
  for (uint32_t j = 0; j < test.height; ++j)
    for (uint32_t i = 0; i < test.width; ++i) {
      if (!mask.empty() && !mask[size_t(j) * test.width + i]) continue;
      ++e.pixels;
      double worst = 0.0;
      for (uint32_t c = 0; c < 3; ++c) {
        double a = test.at(i, j, std::min(c, test.channels - 1)), b = reference.at(i, j, std::min(c, reference.channels - 1));
        double d = std::abs(a - b);
        se += d * d;
        ref2 += b * b;
        worst = std::max(worst, d);
      }
      e.maxAbs = std::max(e.maxAbs, worst);
      if (worst > threshold) ++over;
    }
  double n = 3.0 * std::max<size_t>(1, e.pixels);
  e.rmse = std::sqrt(se / n);
  e.relativeRmse = ref2 > 0.0 ? e.rmse / std::sqrt(ref2 / n) : (e.rmse > 0.0 ? INFINITY : 0.0);
  e.fractionOver = double(over) / std::max<uint32_t>(1, e.pixels);
  e.ssim = ssim(test, reference);
  return e;
}

std::string formatImageError(const ImageError& e) {
  char line[200];
  std::snprintf(line, sizeof line, "RMSE %.5f (relative %.2f %%), SSIM %.4f, max |diff| %.4f, %.3f %% of pixels over threshold",
                e.rmse, 100.0 * e.relativeRmse, e.ssim, e.maxAbs, 100.0 * e.fractionOver);
  return line;
}

ImageData differenceImage(const ImageData& test, const ImageData& reference, float gain) {
  checkSizes(test, reference);
  ImageData d{test.width, test.height, 4, std::vector<float>(size_t(test.width) * test.height * 4, 1.0f)};
  for (uint32_t j = 0; j < test.height; ++j)
    for (uint32_t i = 0; i < test.width; ++i)
      for (uint32_t c = 0; c < 3; ++c)
        d.at(i, j, c) = gain * std::abs(test.at(i, j, std::min(c, test.channels - 1)) -
                                        reference.at(i, j, std::min(c, reference.channels - 1)));
  return d;
}

}  // namespace prism
