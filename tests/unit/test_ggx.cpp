// ggx.h's weight with its Laplace-Beltrami operator (the quadrature prefilter's second-order term),
// against the weight it claims to be and against the mean of that weight over small caps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

TEST(Ggx, CellWeightAveragesTheHorizonsKink) {
  // A cap of radius rho_c across the horizon (n.l = 0), spread s^2 = rho_c^2 / 2: the cell weight
  // (heights uniform over +-rho, rho^2 = 3 s^2 / 2, the variance of the cap's heights) against the
  // cap's mean, where the weight at the cap's centre is 0 below the horizon (100 % off). Measured:
  // within 3 % at alpha 1, 9 % at 0.7, 21 % at 0.3 (the ramp takes (a^2/d)^2 as constant across
  // the cell, and at alpha 0.3 it is not): at most 25 % of the mean, and nearer than the centre's
  // weight in the middle of the band.
  const double rhoCap = 0.2;
  const float s2 = float(rhoCap * rhoCap / 2.0), rho = std::sqrt(1.5f * s2);
  for (double alpha : {0.3, 0.7, 1.0})
    for (double h : {-0.08, -0.03, 0.0, 0.03, 0.08, 0.15}) {
      const double theta = std::acos(h), a2 = alpha * alpha, e = 2.0 - 2.0 * h;
      const double mean = capMean(theta, rhoCap, a2), centre = weight(h, a2);
      const double cell = ggxCellWeight(float(e), float(a2), s2, rho);
      const std::string what = "alpha " + std::to_string(alpha) + " n.l " + std::to_string(h) + ": cell " +
                               std::to_string(cell) + " centre " + std::to_string(centre) + " mean " + std::to_string(mean);
      EXPECT_LT(std::abs(cell - mean), 0.25 * mean) << what;
      if (std::abs(h) <= 0.5 * rho) EXPECT_LT(std::abs(cell - mean), 0.6 * std::abs(centre - mean)) << what;
    }
}

TEST(Ggx, LobeWidthIsWhereTheWeightFallsToAQuarter) {
  // At the chord |R - l| = ggxLobeWidth(alpha) (uncapped), (a^2/d)^2 is a quarter of its peak: the
  // weight is a quarter of it times n.l = 1 - width^2 / 2.
  for (double alpha : {0.02, 0.05, 0.1, 0.2}) {
    const double a2 = alpha * alpha, width = ggxLobeWidth(float(alpha)), nl = 1.0 - 0.5 * width * width;
    EXPECT_NEAR(weight(nl, a2) / weight(1.0, a2), 0.25 * nl, 1e-5) << alpha;
  }
  EXPECT_FLOAT_EQ(ggxLobeWidth(0.9f), 0.5f);  // rough lobes: capped
}
