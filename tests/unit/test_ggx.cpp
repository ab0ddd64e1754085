// ggx.h's weight with its Laplace-Beltrami operator (the quadrature prefilter's second-order term),
// against the weight it claims to be and against the mean of that weight over small caps.
#include <gtest/gtest.h>

#include <cmath>

#include "ggx.h"

using namespace prism::gpu;

namespace {
// The reference's weight (brightTerm's form) for cos(theta) = c: (a^2 / d)^2 (n.l), in double.
double weight(double c, double a2) {
  if (c <= 0.0) return 0.0;
  const double e = 2.0 - 2.0 * c, d = a2 + 0.25 * (1.0 - a2) * e;
  return a2 * a2 / (d * d) * c;
}
// Mean of the weight over the cap of angular radius rho around the direction at angle theta from
// R (a uniform cap on the sphere), by a fine polar quadrature.
double capMean(double theta, double rho, double a2) {
  const int nr = 400, nphi = 400;
  double sum = 0.0, area = 0.0;
  for (int i = 0; i < nr; ++i) {
    const double t = (i + 0.5) / nr * rho, da = std::sin(t);
    for (int j = 0; j < nphi; ++j) {
      const double phi = (j + 0.5) / nphi * 2.0 * M_PI;
      // The point at angle t from the cap's centre (at theta from R), towards phi.
      const double c = std::cos(theta) * std::cos(t) + std::sin(theta) * std::sin(t) * std::cos(phi);
      sum += weight(c, a2) * da;
      area += da;
    }
  }
  return sum / area;
}
}  // namespace

TEST(Ggx, LobeWeightIsTheReferencesWeight) {
  for (double alpha : {0.02, 0.1, 0.3, 0.7, 1.0})
    for (double theta : {0.0, 0.01, 0.1, 0.5, 1.0, 1.5}) {
      const double c = std::cos(theta), e = 2.0 - 2.0 * c;
      const vec2 w = ggxLobeWeightAndLaplacian(float(e), float(alpha * alpha));
      EXPECT_NEAR(w.x, weight(c, alpha * alpha), 1e-5 * weight(0.999999, alpha * alpha)) << alpha << " " << theta;
    }
}

TEST(Ggx, LaplacianGivesTheMeanOverASmallCap) {
  // A cap of radius rho has spread E|x - l|^2 = rho^2 / 2 (to second order): the mean over it is
  // w + rho^2 lap w / 8, within fourth-order terms. Over caps at a quarter of the lobe's width, the
  // second-order term must take away most of the gap between w and the cap's mean.
  for (double alpha : {0.1, 0.3, 0.7})
    for (double theta : {0.0, 0.2, 0.6, 1.2}) {
      const double a2 = alpha * alpha, width = 2.0 * alpha / std::sqrt(1.0 - a2 + 1e-4);
      const double rho = 0.25 * std::min(width, 0.5);
      const double c = std::cos(theta), e = 2.0 - 2.0 * c;
      const vec2 w = ggxLobeWeightAndLaplacian(float(e), float(a2));
      const double mean = capMean(theta, rho, a2);
      const double corrected = double(w.x) + rho * rho / 8.0 * double(w.y);
      const double scale = weight(1.0, a2);  // the peak
      EXPECT_LT(std::abs(corrected - mean), 0.2 * std::abs(double(w.x) - mean) + 1e-5 * scale)
          << "alpha " << alpha << " theta " << theta << ": w " << w.x << " corrected " << corrected << " mean " << mean;
    }
}
