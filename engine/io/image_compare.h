// Image error: what a shortcut costs against the reference, and the golden tests' comparison.
// Metrics over the RGB channels of two images of the same size:
//  - RMSE of linear radiance, also relative to the reference's RMS value;
//  - SSIM (Wang et al. 2004) of the display-encoded luma, 8x8 windows with a stride of 4,
//    C1 = (0.01)^2, C2 = (0.03)^2 for values in [0, 1] (1 = identical; the perceptual metric);
//  - the largest per-channel difference and the fraction of pixels above a threshold.
#pragma once
#include <string>

#include "io/image_io.h"

namespace prism {

struct ImageError {
  double rmse = 0.0;          // root mean square difference, all channels
  double relativeRmse = 0.0;  // rmse / RMS of the reference
  double maxAbs = 0.0;        // largest per-channel difference
  double ssim = 1.0;          // mean SSIM of the luma (display-encoded images)
  double fractionOver = 0.0;  // fraction of pixels whose largest channel difference exceeds `threshold`
  uint32_t pixels = 0;
};

// `threshold` sets fractionOver; a non-empty `mask` (one byte per pixel) limits the RMSE, max and
// fraction to the pixels it marks (SSIM stays whole-image). Throws prism::Error when sizes differ.
ImageError compareImages(const ImageData& test, const ImageData& reference, double threshold = 0.0,
                         const std::vector<uint8_t>& mask = {});
std::string formatImageError(const ImageError& e);

// |test - reference| per channel, scaled by `gain` (alpha 1): the image a failed comparison writes.
ImageData differenceImage(const ImageData& test, const ImageData& reference, float gain = 4.0f);

}  // namespace prism
