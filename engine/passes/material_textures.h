// The materials' textures on the device: every image a material samples, decoded (io/image_io.h),
// resampled to one square size, its mip chain made in linear light, stored as one sRGB 2D array
// (a layer each; PRISM_BIND_TEXTURES). One binding whatever the texture count, so push descriptors
// and the device's per-stage limits hold for any asset. A scene without textures gets one white
// layer (the binding is always valid; no shader reads it).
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

  Bind bind() const { return Bind::sampled(PRISM_BIND_TEXTURES, array_.view, sampler_); }
  // The layer of Scene::images[image] (the scene's image order).
  uint32_t layer(int image) const { return uint32_t(image); }
  uint32_t size() const { return array_.desc.width; }
  uint64_t bytes() const;  // device memory of the texels, all mips

  static constexpr uint32_t kMaxSize = 2048;

 private:
  Image array_;
  UniqueSampler sampler_;
};

}  // namespace prism
