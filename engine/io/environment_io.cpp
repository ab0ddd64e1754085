#include "io/environment_io.h"

#include <OpenEXR/ImfEnvmapAttribute.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "base/error.h"
#include "base/strings.h"
#include "io/cube_exr.h"
#include "io/exr_header.h"
#include "io/image_io.h"

namespace prism {
namespace {

// Non-finite and negative radiance become 0 (counted), alpha becomes 1. Done on the source texels,
// before any resampling: a bad texel must neither spread into its neighbours nor be counted once
// per cube texel it reaches.
void sanitize(ImageData& img, EnvironmentCube& out) {
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    float& v = img.pixels[i];
    if (img.channels == 4 && i % 4 == 3) {
      v = 1.0f;
    } else if (!std::isfinite(v)) {
      v = 0.0f;
      ++out.nonFinite;
    } else if (v < 0.0f) {
      v = 0.0f;
      ++out.negative;
    }
  }
}

// After resampling: finite non-negative sources stay so, unless sums of huge values overflow to
// infinity (a float file can hold 3e38); those become 0 too, counted as non-finite.
void sanitizeResampled(CubeImage& cube, EnvironmentCube& out) {
  for (ImageData& face : cube.faces)
    for (float& v : face.pixels)
      if (!std::isfinite(v)) v = 0.0f, ++out.nonFinite;
}

}  // namespace

bool isCubeExr(const std::filesystem::path& file) {
  try {
    checkExrHeader(file);  // (a corrupt header: not a cube here; the image reader then says why)
    Imf::InputFile in(file.string().c_str());
    return Imf::hasEnvmap(in.header()) && Imf::envmap(in.header()) == Imf::ENVMAP_CUBE;
  } catch (const std::exception&) {
    return false;
  }
}

EnvironmentCube loadEnvironmentFile(const std::filesystem::path& file) {
  EnvironmentCube out;
  const std::string ext = lowerExtension(file);
  if (ext == ".exr" && isCubeExr(file)) {
    CubeExr exr = readCubeExr(file);
    if (exr.mips.levels.empty()) throw Error(file.string() + ": the cube map has no levels");
    out.cube = std::move(exr.mips.levels[0]);
    // The resampling to Vulkan's layout mixes a file pixel's neighbours in: the count is of cube
    // texels touched, and every value is made finite and non-negative.
    for (ImageData& face : out.cube.faces) sanitize(face, out);
  } else {
    ImageData img = readImage(file);
    if (img.displayEncoded) srgbToLinear(img);
    if (img.width != 2 * img.height)
      throw Error(file.string() + ": a lat-long environment must be twice as wide as high, it is " +
                  std::to_string(img.width) + "x" + std::to_string(img.height));
    sanitize(img, out);
    uint32_t n = std::clamp(std::bit_floor(std::max(1u, img.width / 4)), 16u, 1024u);
    out.cube = downsampleCube(cubeFromLatLong(img, 2 * n));  // 2 x 2 supersampling
    sanitizeResampled(out.cube, out);
  }
  return out;
}

EnvironmentCube loadEnvironmentFaces(const std::array<std::filesystem::path, 6>& files) {
  EnvironmentCube out;
  for (int f = 0; f < 6; ++f) {
    ImageData img = readImage(files[f]);
    if (img.displayEncoded) srgbToLinear(img);  // LDR faces are sRGB-encoded
    sanitize(img, out);
    if (img.width != img.height)
      throw Error(files[f].string() + ": a cube face must be square, it is " + std::to_string(img.width) + "x" +
                  std::to_string(img.height));
    if (f == 0) out.cube.size = img.width;
    if (img.width != out.cube.size)
      throw Error(files[f].string() + ": all six faces must have the same size (" + std::to_string(out.cube.size) +
                  "), this one is " + std::to_string(img.width));
    out.cube.faces[f] = std::move(img);
  }
  return out;
}

}  // namespace prism
