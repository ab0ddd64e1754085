// Uploads to and read-backs from device images through staging buffers.
#pragma once
#include <span>

#include "base/host_image.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace prism {

// Copies tightly packed texels of mip 0 (all layers, layer-major) into `image`, then leaves it
// in `after` (usually a shader-read state).
void uploadImage(const Context& ctx, CommandRunner& runner, const Image& image, std::span<const std::byte> texels,
                 ImageState after);

// Every mip level of `image`: levels[m] holds mip m's tightly packed texels, all layers, layer-major.
void uploadImageLevels(const Context& ctx, CommandRunner& runner, const Image& image,
                       std::span<const std::vector<std::byte>> levels, ImageState after);

// Reads mip `mip`, layer `layer` of an RGBA8_UNORM, RGBA16_SFLOAT, RGBA32_SFLOAT or RG32_SFLOAT
// image as float RGBA (RG: b = 0, a = 1). `current` is the image's state; the image is returned to it afterwards.
ImageData readbackImage(const Context& ctx, CommandRunner& runner, const Image& image, ImageState current,
                        uint32_t mip = 0, uint32_t layer = 0);

// All six faces of one mip of a cube image, as a host cube (see readbackImage).
CubeImage readbackCube(const Context& ctx, CommandRunner& runner, const Image& cube, ImageState current, uint32_t mip);

// The first `size` bytes of a device buffer (created with TRANSFER_SRC usage) last written by
// `writer` (stage and access, e.g. a compute shader's storage writes), through a staging copy.
std::vector<std::byte> readbackBuffer(const Context& ctx, CommandRunner& runner, VkBuffer buffer, VkDeviceSize size,
                                      VkPipelineStageFlags2 writerStage, VkAccessFlags2 writerAccess);

uint32_t bytesPerTexel(VkFormat format);

// A device-local buffer of `size` bytes (>= bytes.size(); zero-filled past `bytes`) holding `bytes`,
// of `usage`, ready for `readerStage`'s `readerAccess` once this returns.
Buffer uploadDeviceBuffer(const Context& ctx, CommandRunner& runner, std::span<const std::byte> bytes, VkDeviceSize size,
                          VkBufferUsageFlags usage, VkPipelineStageFlags2 readerStage, VkAccessFlags2 readerAccess);
// A storage buffer, ready for vertex, fragment and compute shaders' reads.
Buffer uploadStorageBuffer(const Context& ctx, CommandRunner& runner, std::span<const std::byte> bytes, VkDeviceSize size);
// A 32-bit index buffer (at least one index's room), ready for indexed draws.
Buffer uploadIndexBuffer(const Context& ctx, CommandRunner& runner, std::span<const uint32_t> indices);

}  // namespace prism
