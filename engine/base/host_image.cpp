#include "base/host_image.h"

#include <cmath>

#include "base/error.h"
#include "cube_map.h"

namespace prism {

ImageData dropAlpha(const ImageData& in) {
  if (in.channels != 4) throw Error("dropAlpha needs an RGBA image");
  ImageData out;
  out.width = in.width;
  out.height = in.height;
  out.channels = 3;
  out.pixels.resize(size_t(in.width) * in.height * 3);
  for (size_t i = 0, n = size_t(in.width) * in.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = in.pixels[i * 4 + c];
  return out;
}

void srgbToLinear(ImageData& image) {
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    if (image.channels == 4 && i % 4 == 3) continue;
    float v = image.pixels[i];
    image.pixels[i] = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
  }
  image.displayEncoded = false;
}

CubeImage makeCube(uint32_t n) {
  if (n == 0) throw Error("makeCube: face size must be at least 1");
  CubeImage cube;
  cube.size = n;
  for (ImageData& face : cube.faces) {
    face.width = face.height = n;
    face.channels = 4;
    face.pixels.assign(size_t(n) * n * 4, 0.0f);
  }
  return cube;
}

CubeImage downsampleCube(const CubeImage& c) {
  if (c.size < 2 || c.size % 2) throw Error("downsampleCube: the face size must be even");
  CubeImage out = makeCube(c.size / 2);
  forEachCubeTexel(out.size, [&](uint32_t f, uint32_t x, uint32_t y) {
        glm::vec4 sum(0.0f);
        float weight = 0.0f;
        for (uint32_t dy = 0; dy < 2; ++dy)
          for (uint32_t dx = 0; dx < 2; ++dx) {
            uint32_t i = 2 * x + dx, j = 2 * y + dy;
            float w = gpu::cubeTexelSolidAngle(i, j, c.size);
            for (int ch = 0; ch < 4; ++ch) sum[ch] += w * c.faces[f].at(i, j, uint32_t(ch));
            weight += w;
          }
        for (int ch = 0; ch < 4; ++ch) out.faces[f].at(x, y, uint32_t(ch)) = sum[ch] / weight;
      });
  return out;
}

CubeMips cubeMipChain(const CubeImage& level0) {
  CubeMips m;
  m.levels.push_back(level0);
  while (m.levels.back().size > 1) m.levels.push_back(downsampleCube(m.levels.back()));
  return m;
}

}  // namespace prism
