#include "passes/material_textures.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <iostream>

#include "io/image_io.h"
#include "shared.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {
namespace {

// RGBA in linear light (colour) with alpha as it is.
struct Linear {
  uint32_t size = 0;
  std::vector<glm::vec4> texels;
};

// `image` (decoded) bilinearly resampled to n x n at texel centres, in linear light.
Linear resample(const ImageData& image, uint32_t n) {
  Linear out;
  out.size = n;
  out.texels.resize(size_t(n) * n);
  const int w = int(image.width), h = int(image.height);
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return glm::vec4(image.at(uint32_t(x), uint32_t(y), 0), image.at(uint32_t(x), uint32_t(y), 1), image.at(uint32_t(x), uint32_t(y), 2),
                     image.at(uint32_t(x), uint32_t(y), 3));
  };
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const float x = (float(i) + 0.5f) * float(w) / float(n) - 0.5f, y = (float(j) + 0.5f) * float(h) / float(n) - 0.5f;
      const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
      const float tx = x - float(x0), ty = y - float(y0);
      out.texels[size_t(j) * n + i] = (at(x0, y0) * (1 - tx) + at(x0 + 1, y0) * tx) * (1 - ty) +
                                      (at(x0, y0 + 1) * (1 - tx) + at(x0 + 1, y0 + 1) * tx) * ty;
    }
  return out;
}

Linear halve(const Linear& a) {
  Linear out;
  out.size = std::max(1u, a.size / 2);
  out.texels.resize(size_t(out.size) * out.size);
  for (uint32_t j = 0; j < out.size; ++j)
    for (uint32_t i = 0; i < out.size; ++i) {
      glm::vec4 sum(0.0f);
      for (uint32_t dy = 0; dy < 2; ++dy)
        for (uint32_t dx = 0; dx < 2; ++dx)
          sum += a.texels[size_t(std::min(2 * j + dy, a.size - 1)) * a.size + std::min(2 * i + dx, a.size - 1)];
      out.texels[size_t(j) * out.size + i] = 0.25f * sum;
    }
  return out;
}

uint8_t encodeSrgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::lround(s * 255.0f));
}

// One array: `layers` (linear-light images, all of the layer size) with their mips, stored as
// `format` (sRGB: colour encoded; UNORM: as they are).
Image makeArray(const Context& ctx, CommandRunner& runner, const std::vector<const ImageData*>& layers, uint32_t size,
                VkFormat format) {
  const bool srgb = format == VK_FORMAT_R8G8B8A8_SRGB;
  ImageDesc desc;
  desc.format = format;
  desc.width = desc.height = size;
  desc.mipLevels = mipCount(size);
  desc.arrayLayers = uint32_t(std::max<size_t>(layers.size(), 1));
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  Image array = createImage(ctx, desc);
  std::vector<std::vector<std::byte>> levels(desc.mipLevels);
  for (uint32_t m = 0; m < desc.mipLevels; ++m) {
    const uint32_t n = std::max(1u, size >> m);
    levels[m].resize(size_t(n) * n * 4 * desc.arrayLayers);
  }
  auto encode = [&](float v, bool colour) {
    return colour ? encodeSrgb(v) : uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  for (uint32_t layer = 0; layer < desc.arrayLayers; ++layer) {
    Linear level = layers.empty() ? Linear{1, {glm::vec4(1.0f)}} : resample(*layers[layer], size);
    for (uint32_t m = 0; m < desc.mipLevels; ++m) {
      if (m > 0) level = halve(level);
      const uint32_t n = std::max(1u, size >> m);
      auto* out = reinterpret_cast<uint8_t*>(levels[m].data()) + size_t(layer) * n * n * 4;
      for (size_t t = 0; t < size_t(n) * n; ++t) {
        const glm::vec4 v = level.texels[std::min(t, level.texels.size() - 1)];
        for (int c = 0; c < 3; ++c) out[4 * t + size_t(c)] = encode(v[c], srgb);
        out[4 * t + 3] = encode(v.a, false);
      }
    }
  }
  uploadImageLevels(ctx, runner, array, levels,
                    {VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  return array;
}

}  // namespace

MaterialTextures::MaterialTextures(const Context& ctx, CommandRunner& runner, const Scene& scene) {
  // Which images are read as colour and which as data.
  std::vector<bool> asSrgb(scene.images.size(), false), asLinear(scene.images.size(), false);
  for (const Material& m : scene.materials) {
    const auto textures = m.textures();
    for (size_t k = 0; k < textures.size(); ++k)
      if (textures[k]->image >= 0) (Material::kSrgb[k] ? asSrgb : asLinear).at(size_t(textures[k]->image)) = true;
  }
  const uint32_t limit = std::min(kMaxSize, std::bit_floor(ctx.limits().maxImageDimension2D));
  std::vector<ImageData> decoded(scene.images.size());
  uint32_t size = 1;
  for (size_t i = 0; i < scene.images.size(); ++i) {
    if (!asSrgb[i] && !asLinear[i]) continue;
    const TextureImage& t = scene.images[i];
    ImageData d = decodeImage(t.encoded, t.extension, t.name);
    size = std::max(size, std::bit_ceil(std::max(d.width, d.height)));
    if (std::max(d.width, d.height) > limit)
      std::cerr << "warning: " << t.name << ": " << d.width << " x " << d.height << " is downscaled to " << limit << " x "
                << limit << " (the texture size limit)\n";
    decoded[i] = std::move(d);
  }
  size = std::min(size, limit);
  // Colour images are decoded to linear light (8-bit files are sRGB-encoded); data images are used
  // as stored.
  std::vector<ImageData> colour(scene.images.size());
  std::vector<const ImageData*> srgbLayers, linearLayers;
  srgbLayer_.assign(scene.images.size(), ~0u);
  linearLayer_.assign(scene.images.size(), ~0u);
  for (size_t i = 0; i < scene.images.size(); ++i) {
    if (asSrgb[i]) {
      colour[i] = decoded[i];
      if (colour[i].displayEncoded) srgbToLinear(colour[i]);
      srgbLayer_[i] = uint32_t(srgbLayers.size());
      srgbLayers.push_back(&colour[i]);
    }
    if (asLinear[i]) {
      linearLayer_[i] = uint32_t(linearLayers.size());
      linearLayers.push_back(&decoded[i]);
    }
  }
  for (size_t n : {srgbLayers.size(), linearLayers.size()})
    if (n > ctx.limits().maxImageArrayLayers)
      throw Error(scene.file.string() + ": " + std::to_string(n) + " texture images, more than the device's " +
                  std::to_string(ctx.limits().maxImageArrayLayers) + " array layers (maxImageArrayLayers)");
  srgb_ = makeArray(ctx, runner, srgbLayers, srgbLayers.empty() ? 1 : size, VK_FORMAT_R8G8B8A8_SRGB);
  linear_ = makeArray(ctx, runner, linearLayers, linearLayers.empty() ? 1 : size, VK_FORMAT_R8G8B8A8_UNORM);
  // Repeat filtering; the other wrap modes are applied to the coordinates in the shaders (a layer
  // of an array cannot have a sampler of its own).
  SamplerDesc sd;
  sd.addressU = sd.addressV = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  sampler_ = createSampler(ctx, sd);
}

uint64_t MaterialTextures::bytes() const {
  uint64_t total = 0;
  for (const Image* a : {&srgb_, &linear_})
    for (uint32_t m = 0; m < a->desc.mipLevels; ++m) {
      const uint64_t n = std::max(1u, a->desc.width >> m);
      total += n * n * 4 * a->layers();
    }
  return total;
}

}  // namespace prism
