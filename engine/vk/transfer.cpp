#include "vk/transfer.h"

#include <algorithm>
#include <cstring>

#include <glm/gtc/packing.hpp>

#include "vk/check.h"

namespace prism {

uint32_t bytesPerTexel(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8G8B8A8_UNORM: return 4;
    case VK_FORMAT_R8G8B8A8_SRGB: return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_R32_UINT: return 4;
    default: throw Error("bytesPerTexel: unsupported format " + std::to_string(int(format)));
  }
}

void uploadImage(const Context& ctx, CommandRunner& runner, const Image& image, std::span<const std::byte> texels,
                 ImageState after) {
  const ImageDesc& d = image.desc;
  VkDeviceSize size = VkDeviceSize(d.width) * d.height * image.layers() * bytesPerTexel(d.format);
  if (texels.size() != size) throw Error("uploadImage: texel data size does not match the image");
  Buffer staging = createBuffer(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  std::memcpy(staging.mapped, texels.data(), size);
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(image.image, state::undefined, state::transferDst)});
  VkBufferImageCopy region{};
  region.imageSubresource = {d.aspect, 0, 0, image.layers()};
  region.imageExtent = {d.width, d.height, 1};
  vkCmdCopyBufferToImage(cmd, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  pipelineBarrier(cmd, {}, {imageBarrier(image.image, state::transferDst, after)});
  runner.submitAndWait();
}

void uploadImageLevels(const Context& ctx, CommandRunner& runner, const Image& image,
                       std::span<const std::vector<std::byte>> levels, ImageState after) {
  const ImageDesc& d = image.desc;
  if (levels.size() != d.mipLevels) throw Error("uploadImageLevels: one texel array per mip level is needed");
  VkDeviceSize total = 0;
  std::vector<VkBufferImageCopy> regions;
  for (uint32_t m = 0; m < d.mipLevels; ++m) {
    const uint32_t w = std::max(1u, d.width >> m), h = std::max(1u, d.height >> m);
    const VkDeviceSize size = VkDeviceSize(w) * h * image.layers() * bytesPerTexel(d.format);
    if (levels[m].size() != size) throw Error("uploadImageLevels: the texel data of mip " + std::to_string(m) + " does not match the image");
    VkBufferImageCopy region{};
    region.bufferOffset = total;
    region.imageSubresource = {d.aspect, m, 0, image.layers()};
    region.imageExtent = {w, h, 1};
    regions.push_back(region);
    total += size;
  }
  Buffer staging = createBuffer(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  for (uint32_t m = 0; m < d.mipLevels; ++m)
    std::memcpy(static_cast<std::byte*>(staging.mapped) + regions[m].bufferOffset, levels[m].data(), levels[m].size());
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(image.image, state::undefined, state::transferDst)});
  vkCmdCopyBufferToImage(cmd, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(regions.size()),
                         regions.data());
  pipelineBarrier(cmd, {}, {imageBarrier(image.image, state::transferDst, after)});
  runner.submitAndWait();
}

std::vector<std::byte> readbackBuffer(const Context& ctx, CommandRunner& runner, VkBuffer buffer, VkDeviceSize size,
                                      VkPipelineStageFlags2 writerStage, VkAccessFlags2 writerAccess) {
  Buffer staging = createBuffer(ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {bufferBarrier(buffer, writerStage, writerAccess, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT)},
                  {});
  const VkBufferCopy region{0, 0, size};
  vkCmdCopyBuffer(cmd, buffer, staging.buffer, 1, &region);
  pipelineBarrier(cmd,
                  {bufferBarrier(staging.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                 VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT)},
                  {});
  runner.submitAndWait();
  std::vector<std::byte> out(size);
  std::memcpy(out.data(), staging.mapped, size);
  return out;
}

ImageData readbackImage(const Context& ctx, CommandRunner& runner, const Image& image, ImageState current,
                        uint32_t mip, uint32_t layer) {
  const ImageDesc& d = image.desc;
  uint32_t w = std::max(1u, d.width >> mip), h = std::max(1u, d.height >> mip);
  uint32_t bpt = bytesPerTexel(d.format);
  Buffer staging = createBuffer(ctx, VkDeviceSize(w) * h * bpt, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
  MipRange range{mip, 1, layer, 1};
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(image.image, current, state::transferSrc, range)});
  VkBufferImageCopy region{};
  region.imageSubresource = {d.aspect, mip, layer, 1};
  region.imageExtent = {w, h, 1};
  vkCmdCopyImageToBuffer(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.buffer, 1, &region);
  pipelineBarrier(cmd,
                  {bufferBarrier(staging.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                 VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT)},
                  {imageBarrier(image.image, state::transferSrc, current, range)});
  runner.submitAndWait();

  ImageData out;
  out.width = w;
  out.height = h;
  out.channels = 4;
  out.pixels.assign(size_t(w) * h * 4, 0.0f);
  const auto* bytes = static_cast<const unsigned char*>(staging.mapped);
  const uint32_t components = d.format == VK_FORMAT_R32G32_SFLOAT ? 2 : 4;  // RG: b = 0, a = 1
  for (size_t t = 0; t < size_t(w) * h; ++t) {
    if (components == 2) out.pixels[t * 4 + 3] = 1.0f;
    for (uint32_t c = 0; c < components; ++c) {
      size_t i = t * components + c;
      float& v = out.pixels[t * 4 + c];
      if (d.format == VK_FORMAT_R8G8B8A8_UNORM) {
        v = bytes[i] / 255.0f;
      } else if (d.format == VK_FORMAT_R16G16B16A16_SFLOAT) {
        uint16_t hv;
        std::memcpy(&hv, bytes + i * 2, 2);
        v = glm::unpackHalf1x16(hv);
      } else if (d.format == VK_FORMAT_R32G32B32A32_SFLOAT || d.format == VK_FORMAT_R32G32_SFLOAT) {
        std::memcpy(&v, bytes + i * 4, 4);
      } else {
        throw Error("readbackImage: unsupported format");
      }
    }
  }
  return out;
}

CubeImage readbackCube(const Context& ctx, CommandRunner& runner, const Image& cube, ImageState current, uint32_t mip) {
  if (!cube.desc.cube) throw Error("readbackCube: not a cube image");
  CubeImage out;
  out.size = std::max(1u, cube.desc.width >> mip);
  for (uint32_t face = 0; face < 6; ++face) out.faces[face] = readbackImage(ctx, runner, cube, current, mip, face);
  return out;
}

Buffer uploadDeviceBuffer(const Context& ctx, CommandRunner& runner, std::span<const std::byte> bytes, VkDeviceSize size,
                          VkBufferUsageFlags usage, VkPipelineStageFlags2 readerStage, VkAccessFlags2 readerAccess) {
  if (size < bytes.size() || size == 0) throw Error("uploadDeviceBuffer: a buffer of " + std::to_string(size) + " bytes cannot hold " + std::to_string(bytes.size()));
  Buffer staging = createBuffer(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
  std::memset(staging.mapped, 0, size);
  if (!bytes.empty()) std::memcpy(staging.mapped, bytes.data(), bytes.size());  // data() may be null
  Buffer b = createBuffer(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Device);
  VkCommandBuffer cmd = runner.begin();
  VkBufferCopy region{0, 0, size};
  vkCmdCopyBuffer(cmd, staging.buffer, b.buffer, 1, &region);
  pipelineBarrier(cmd, {bufferBarrier(b.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, readerStage, readerAccess)}, {});
  runner.submitAndWait();
  return b;
}

Buffer uploadStorageBuffer(const Context& ctx, CommandRunner& runner, std::span<const std::byte> bytes, VkDeviceSize size) {
  return uploadDeviceBuffer(ctx, runner, bytes, size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

Buffer uploadIndexBuffer(const Context& ctx, CommandRunner& runner, std::span<const uint32_t> indices) {
  return uploadDeviceBuffer(ctx, runner, std::as_bytes(indices), std::max<VkDeviceSize>(indices.size_bytes(), 4), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                            VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT);
}

}  // namespace prism
