// The reference renderer's table for drawing directions of the distant environment in proportion
// to its light (luminance x solid angle per texel; a row, then a texel of it, by inverting their
// cumulative distributions, which keeps the points' stratification), so that a
// small, bright sun is found by every gather instead of by chance (reference.comp, combined with
// the BRDF's own sampling by multiple importance sampling).
#pragma once
#include <vector>

#include "base/host_image.h"
#include "cube_map.h"
#include "shared.h"

namespace prism {

// The table of `cube` (6 n^2 entries, face-major then row-major, GpuEnvSample): texel k is drawn
// with probability pdf_k = Y_k omega_k / sum(Y omega), Y the largest luminance (Rec. 709, negative
// and non-finite values as 0) of the texel and its eight neighbours (across face edges), omega its
// exact solid angle. Empty when the cube holds no light.
std::vector<gpu::GpuEnvSample> environmentSamplingTable(const CubeImage& cube);

// The probability with which the table draws texel k (for tests: its row's step of rowCdf times
// its step of cdf; equal to pdf_k up to rounding).
std::vector<double> drawProbabilities(const std::vector<gpu::GpuEnvSample>& table);

}  // namespace prism
