#include "present/presenter.h"

#include "vk/commands.h"

#include "vk/check.h"

namespace prism {
namespace {

constexpr VkPipelineStageFlags2 kTransfer = VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;
// The acquire semaphore is waited for at the transfer stages; the first barrier chains onto it.
constexpr ImageState kAcquired{kTransfer, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
constexpr ImageState kTransferRead{kTransfer, VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
constexpr ImageState kTransferWrite{kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
// The render-done semaphore is signalled at the transfer stages, which the last barrier chains
// into; vkQueuePresentKHR makes the writes visible itself.
constexpr ImageState kPresent{kTransfer, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR};

VkFormatFeatureFlags optimalFeatures(const Context& ctx, VkFormat format) {
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format, &props);
  return props.optimalTilingFeatures;
}

void copyOrBlit(VkCommandBuffer cmd, const Context& ctx, const Image& source, VkImage target, VkFormat targetFormat,
                VkExtent2D extent) {
  const ImageDesc& d = source.desc;
  if (d.format == targetFormat && d.width == extent.width && d.height == extent.height) {
    VkImageCopy region{};
    region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.extent = {extent.width, extent.height, 1};
    vkCmdCopyImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   1, &region);
    return;
  }
  const VkFormatFeatureFlags srcFeatures = optimalFeatures(ctx, d.format);
  if (!(srcFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT) ||
      !(optimalFeatures(ctx, targetFormat) & VK_FORMAT_FEATURE_BLIT_DST_BIT))
    throw Error("the device cannot blit the frame into the swapchain's format");
  VkImageBlit region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.srcOffsets[1] = {int32_t(d.width), int32_t(d.height), 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.dstOffsets[1] = {int32_t(extent.width), int32_t(extent.height), 1};
  const VkFilter filter =
      (srcFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  vkCmdBlitImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                 &region, filter);
}

}  // namespace

Presenter::Presenter(const Context& ctx, VkSurfaceKHR surface, VkExtent2D extent)
    : ctx_(ctx),
      swapchain_(ctx, surface, extent),
      pool_(createCommandPool(ctx)),
      cmd_(allocateCommandBuffer(ctx, pool_)),
      acquired_(createSemaphore(ctx)),
      done_(createFence(ctx, true)) {}

Presenter::~Presenter() {
  // No throwing here: a lost device has been reported by whoever saw it first.
  vkDeviceWaitIdle(ctx_.device());
}

void Presenter::wait() {
  VkFence fence = done_;
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
}

void Presenter::recreate(VkExtent2D extent) { swapchain_.recreate(extent); }

Swapchain::Status Presenter::present(const Image& source, ImageState state, ImageData* capture) {
  wait();  // the command buffer and the acquire semaphore are free again
  uint32_t index = 0;
  const Swapchain::Status acquired = swapchain_.acquire(acquired_, &index);
  if (acquired == Swapchain::Status::OutOfDate) return acquired;

  Buffer readback;
  if (capture) {
    const VkExtent2D e = swapchain_.extent();
    readback = createBuffer(ctx_, VkDeviceSize(e.width) * e.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            MemoryUse::Readback);
  }
  record(source, state, index, capture ? &readback : nullptr);
  submit(index);
  const Swapchain::Status presented = swapchain_.present(index);
  if (capture) {
    wait();
    *capture = readCapture(readback);
  }
  return acquired == Swapchain::Status::Suboptimal ? Swapchain::Status::Suboptimal : presented;
}

void Presenter::record(const Image& source, ImageState state, uint32_t index, const Buffer* readback) {
  const VkImage target = swapchain_.image(index);
  const VkExtent2D extent = swapchain_.extent();
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));

  pipelineBarrier(cmd_, {}, {imageBarrier(source.image, state, kTransferRead), imageBarrier(target, kAcquired, kTransferWrite)});
  copyOrBlit(cmd_, ctx_, source, target, swapchain_.format(), extent);
  ImageState last = kTransferWrite;
  if (readback) {
    pipelineBarrier(cmd_, {}, {imageBarrier(target, kTransferWrite, state::transferSrc)});
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cmd_, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->buffer, 1, &region);
    pipelineBarrier(cmd_,
                    {bufferBarrier(readback->buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT)},
                    {});
    last = state::transferSrc;
  }
  pipelineBarrier(cmd_, {}, {imageBarrier(source.image, kTransferRead, state), imageBarrier(target, last, kPresent)});
  VK_CHECK(vkEndCommandBuffer(cmd_));
}

void Presenter::submit(uint32_t index) {
  VkSemaphoreSubmitInfo acquiredInfo{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  acquiredInfo.semaphore = acquired_;
  acquiredInfo.stageMask = kTransfer;
  VkSemaphoreSubmitInfo doneInfo{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  doneInfo.semaphore = swapchain_.renderDone(index);
  doneInfo.stageMask = kTransfer;
  VkCommandBufferSubmitInfo cbsi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbsi.commandBuffer = cmd_;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.waitSemaphoreInfoCount = 1;
  si.pWaitSemaphoreInfos = &acquiredInfo;
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbsi;
  si.signalSemaphoreInfoCount = 1;
  si.pSignalSemaphoreInfos = &doneInfo;
  VkFence fence = done_;
  VK_CHECK(vkResetFences(ctx_.device(), 1, &fence));
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, fence));
}

ImageData Presenter::readCapture(const Buffer& readback) const {
  const VkExtent2D e = swapchain_.extent();
  const bool bgra = swapchain_.format() == VK_FORMAT_B8G8R8A8_UNORM;
  const auto* bytes = static_cast<const unsigned char*>(readback.mapped);
  ImageData out;
  out.width = e.width;
  out.height = e.height;
  out.channels = 4;
  out.pixels.resize(size_t(e.width) * e.height * 4);
  for (size_t t = 0; t < size_t(e.width) * e.height; ++t) {
    const unsigned char* p = bytes + t * 4;
    out.pixels[t * 4 + 0] = (bgra ? p[2] : p[0]) / 255.0f;
    out.pixels[t * 4 + 1] = p[1] / 255.0f;
    out.pixels[t * 4 + 2] = (bgra ? p[0] : p[2]) / 255.0f;
    out.pixels[t * 4 + 3] = p[3] / 255.0f;
  }
  return out;
}

}  // namespace prism
