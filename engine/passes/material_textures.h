// The materials' textures on the device: every image a material samples, decoded (io/image_io.h),
// resampled to one square size, its mip chain made in linear light, stored in one of two 2D arrays
// (a layer each): colour (base colour, emissive) in an sRGB one (PRISM_BIND_TEXTURES), data
// (metallic-roughness) in a linear one (PRISM_BIND_LINEAR_TEXTURES); an image used both ways has a
// layer in each. Two bindings whatever the texture count, so push descriptors and the device's
// per-stage limits hold for any asset. An array no material reads holds one white layer (the
// binding is always valid).
#pragma once
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class MaterialTextures {
 public:
  // Throws prism::Error naming the image when it cannot be decoded, or when there are more images
  // than the device's array layers. Images larger than the layer size (kMaxSize, and the device's
  // maxImageDimension2D) are downscaled with one warning.
  MaterialTextures(const Context& ctx, CommandRunner& runner, const Scene& scene);

  Bind bind(bool srgb) const {
    return Bind::sampled(srgb ? PRISM_BIND_TEXTURES : PRISM_BIND_LINEAR_TEXTURES, (srgb ? srgb_ : linear_).view, sampler_);
  }
  // The layer of Scene::images[image] in the sRGB or the linear array.
  uint32_t layer(int image, bool srgb) const { return (srgb ? srgbLayer_ : linearLayer_).at(size_t(image)); }
  uint32_t size() const { return std::max(srgb_.desc.width, linear_.desc.width); }
  uint64_t bytes() const;  // device memory of the texels, all mips, both arrays

  static constexpr uint32_t kMaxSize = 2048;

 private:
  Image srgb_, linear_;
  std::vector<uint32_t> srgbLayer_, linearLayer_;  // per scene image (~0u: not in that array)
  UniqueSampler sampler_;
};

}  // namespace prism
