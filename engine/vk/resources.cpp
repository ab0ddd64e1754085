#include "vk/resources.h"

#include <bit>

#include "vk/check.h"

namespace prism {

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use) {
  VkDevice dev = ctx.device();
  Buffer b;
  b.size = size;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = size;
  bci.usage = usage;
  bci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer raw;
  VK_CHECK(vkCreateBuffer(dev, &bci, nullptr, &raw));
  b.buffer = UniqueBuffer(dev, raw);

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev, raw, &req);
  VkMemoryPropertyFlags flags = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  if (use == MemoryUse::Upload) flags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  if (use == MemoryUse::Readback)
    flags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  try {
    mai.memoryTypeIndex = ctx.memoryType(req.memoryTypeBits, flags);
  } catch (const Error&) {
    if (use != MemoryUse::Readback) throw;
    mai.memoryTypeIndex = ctx.memoryType(req.memoryTypeBits, flags & ~VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
  }
  VkDeviceMemory mem;
  VK_CHECK(vkAllocateMemory(dev, &mai, nullptr, &mem));
  b.memory = UniqueMemory(dev, mem);
  VK_CHECK(vkBindBufferMemory(dev, raw, mem, 0));
  if (use != MemoryUse::Device) VK_CHECK(vkMapMemory(dev, mem, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

uint32_t mipCount(uint32_t size) { return size ? uint32_t(std::bit_width(size)) : 0; }

namespace {
UniqueImageView makeView(VkDevice dev, VkImage image, VkImageViewType type, VkFormat format, VkImageAspectFlags aspect,
                         uint32_t baseMip, uint32_t mips, uint32_t layers, uint32_t baseLayer = 0) {
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = image;
  vci.viewType = type;
  vci.format = format;
  vci.subresourceRange = {aspect, baseMip, mips, baseLayer, layers};
  VkImageView view;
  VK_CHECK(vkCreateImageView(dev, &vci, nullptr, &view));
  return UniqueImageView(dev, view);
}
}  // namespace

Image createImage(const Context& ctx, const ImageDesc& desc) {
  const auto& limits = ctx.limits();
  uint32_t maxDim = desc.cube ? limits.maxImageDimensionCube : limits.maxImageDimension2D;
  if (desc.width == 0 || desc.height == 0 || desc.width > maxDim || desc.height > maxDim)
    throw Error("image size " + std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                " is outside the device limit 1.." + std::to_string(maxDim) + (desc.cube ? " (maxImageDimensionCube)" : ""));
  if (desc.arrayLayers > limits.maxImageArrayLayers)
    throw Error("image of " + std::to_string(desc.arrayLayers) + " layers is over the device limit of " +
                std::to_string(limits.maxImageArrayLayers) + " (maxImageArrayLayers)");
  if (desc.mipLevels == 0 || desc.mipLevels > mipCount(std::max(desc.width, desc.height)))
    throw Error("image mip level count " + std::to_string(desc.mipLevels) + " is out of range");

  VkDevice dev = ctx.device();
  Image img;
  img.desc = desc;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.flags = desc.cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = desc.format;
  ici.extent = {desc.width, desc.height, 1};
  ici.mipLevels = desc.mipLevels;
  ici.arrayLayers = img.layers();
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = desc.usage;
  ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage raw;
  VK_CHECK(vkCreateImage(dev, &ici, nullptr, &raw));
  img.image = UniqueImage(dev, raw);

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, raw, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = ctx.memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory mem;
  VK_CHECK(vkAllocateMemory(dev, &mai, nullptr, &mem));
  img.memory = UniqueMemory(dev, mem);
  VK_CHECK(vkBindImageMemory(dev, raw, mem, 0));

  img.view = makeView(dev, raw,
                      desc.cube ? VK_IMAGE_VIEW_TYPE_CUBE : desc.arrayLayers ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D,
                      desc.format, desc.aspect, 0, desc.mipLevels, img.layers());
  if (desc.usage & VK_IMAGE_USAGE_STORAGE_BIT) {
    for (uint32_t m = 0; m < desc.mipLevels; ++m)
      img.mipViews.push_back(makeView(dev, raw, desc.cube || desc.arrayLayers ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D,
                                      desc.format, desc.aspect, m, 1, img.layers()));
  }
  return img;
}

UniqueImageView createImageView(const Context& ctx, const Image& image, VkImageViewType type, uint32_t mip,
                                uint32_t baseLayer, uint32_t layers, uint32_t mips) {
  if (mips == 0 || mip + mips > image.desc.mipLevels || baseLayer + layers > image.layers())
    throw Error("image view outside its image (mip " + std::to_string(mip) + ", layers " + std::to_string(baseLayer) + ".." +
                std::to_string(baseLayer + layers) + ")");
  return makeView(ctx.device(), image.image, type, image.desc.format, image.desc.aspect, mip, mips, layers, baseLayer);
}

UniqueSampler createSampler(const Context& ctx, const SamplerDesc& desc) {
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.magFilter = desc.filter;
  sci.minFilter = desc.filter;
  sci.mipmapMode = desc.mipmap;
  sci.addressModeU = desc.addressU;
  sci.addressModeV = desc.addressV;
  sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sci.maxLod = VK_LOD_CLAMP_NONE;
  sci.compareEnable = desc.compare ? VK_TRUE : VK_FALSE;
  sci.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkSampler s;
  VK_CHECK(vkCreateSampler(ctx.device(), &sci, nullptr, &s));
  return UniqueSampler(ctx.device(), s);
}

}  // namespace prism
