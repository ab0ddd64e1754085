// Buffers, images (2D and cube, with one view per mip for storage writes) and samplers.
#pragma once
#include <algorithm>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace prism {

struct Buffer {
  UniqueBuffer buffer;
  UniqueMemory memory;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // non-null for host-visible buffers (persistently mapped)
};

enum class MemoryUse { Device, Upload, Readback };

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);

struct ImageDesc {
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  uint32_t width = 1, height = 1;
  uint32_t mipLevels = 1;
  bool cube = false;  // 6 layers, cube-compatible; `view` is then a VK_IMAGE_VIEW_TYPE_CUBE
  uint32_t arrayLayers = 0;  // not a cube: a 2D array of this many layers (`view` a 2D_ARRAY); 0: one 2D image
  VkImageUsageFlags usage = 0;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

struct Image {
  UniqueImage image;
  UniqueMemory memory;
  UniqueImageView view;                  // all mips (and faces): for sampling
  std::vector<UniqueImageView> mipViews; // one per mip, all layers (2D array for cubes): for storage
  ImageDesc desc;
  uint32_t layers() const { return desc.cube ? 6u : std::max(desc.arrayLayers, 1u); }
};

Image createImage(const Context& ctx, const ImageDesc& desc);
// A further view of `image`: `layers` layers from `baseLayer` of `mips` mips from `mip` (e.g. one
// layer of an array as a 2D attachment, or a cube's faces as a 2D array for texelFetch).
UniqueImageView createImageView(const Context& ctx, const Image& image, VkImageViewType type, uint32_t mip,
                                uint32_t baseLayer, uint32_t layers, uint32_t mips = 1);

uint32_t mipCount(uint32_t size);

struct SamplerDesc {
  VkFilter filter = VK_FILTER_LINEAR;
  VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  VkSamplerAddressMode addressU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSamplerAddressMode addressV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  bool compare = false;  // a depth comparison sampler: 1 where the reference <= the stored depth (LESS_OR_EQUAL)
};

UniqueSampler createSampler(const Context& ctx, const SamplerDesc& desc);

}  // namespace prism
