#include "io/environment_io.h"

#include <OpenEXR/ImfEnvmapAttribute.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "io/cube_exr.h"
#include "vk/check.h"

namespace prism {
namespace {

// Non-finite and negative radiance become 0 (counted), alpha becomes 1.
void sanitize(CubeImage& cube, EnvironmentCube& out) {
  for (ImageData& face : cube.faces)
    for (size_t i = 0; i < face.pixels.size(); ++i) {
      float& v = face.pixels[i];
      if (i % 4 == 3) {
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

// Non-finite texels of a source image become 0 before any filtering spreads them.
size_t zeroNonFinite(ImageData& img) {
  size_t n = 0;
  for (float& v : img.pixels)
    if (!std::isfinite(v)) v = 0.0f, ++n;
  return n;
}

}  // namespace

bool isCubeExr(const std::filesystem::path& file) {
  try {
    Imf::InputFile in(file.string().c_str());
    return Imf::hasEnvmap(in.header()) && Imf::envmap(in.header()) == Imf::ENVMAP_CUBE;
  } catch (const std::exception&) {
    return false;
  }
}

EnvironmentCube loadEnvironmentFile(const std::filesystem::path& file) {
  EnvironmentCube out;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".exr" && isCubeExr(file)) {
    out.cube = readCubeExr(file).mips.levels.at(0);
  } else {
    ImageData img = readImage(file);
    if (img.displayEncoded) srgbToLinear(img);
    if (img.width != 2 * img.height)
      throw Error(file.string() + ": a lat-long environment must be twice as wide as high, it is " +
                  std::to_string(img.width) + "x" + std::to_string(img.height));
    out.nonFinite = zeroNonFinite(img);
    uint32_t n = std::clamp(std::bit_floor(std::max(1u, img.width / 4)), 16u, 1024u);
    out.cube = downsampleCube(cubeFromLatLong(img, 2 * n));  // 2 x 2 supersampling
  }
  sanitize(out.cube, out);
  return out;
}

EnvironmentCube loadEnvironmentFaces(const std::array<std::filesystem::path, 6>& files) {
  EnvironmentCube out;
  for (int f = 0; f < 6; ++f) {
    ImageData img = readImage(files[f]);
    if (img.displayEncoded) srgbToLinear(img);  // LDR faces are sRGB-encoded
    out.nonFinite += zeroNonFinite(img);
    if (img.width != img.height)
      throw Error(files[f].string() + ": a cube face must be square, it is " + std::to_string(img.width) + "x" +
                  std::to_string(img.height));
    if (f == 0) out.cube.size = img.width;
    if (img.width != out.cube.size)
      throw Error(files[f].string() + ": all six faces must have the same size (" + std::to_string(out.cube.size) +
                  "), this one is " + std::to_string(img.width));
    out.cube.faces[f] = std::move(img);
  }
  sanitize(out.cube, out);
  return out;
}

}  // namespace prism
