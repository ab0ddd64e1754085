#include "present/swapchain.h"

#include "vk/commands.h"

#include <algorithm>

#include "vk/check.h"

namespace prism {
namespace {

constexpr VkImageUsageFlags kUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

// UNORM formats only: the frame being presented already holds sRGB-encoded values, so an _SRGB
// swapchain would encode them twice. RGBA first (a plain copy from the display image), then BGRA.
VkSurfaceFormatKHR chooseFormat(VkPhysicalDevice pd, VkSurfaceKHR surface) {
  uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, formats.data()));
  for (VkFormat want : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM})
    for (const auto& f : formats)
      if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  throw Error("the window surface offers neither R8G8B8A8_UNORM nor B8G8R8A8_UNORM (sRGB non-linear colour space)");
}

VkExtent2D chooseExtent(const VkSurfaceCapabilitiesKHR& caps, VkExtent2D wanted) {
  if (caps.currentExtent.width != UINT32_MAX) return caps.currentExtent;  // the surface decides
  return {std::clamp(wanted.width, caps.minImageExtent.width, caps.maxImageExtent.width),
          std::clamp(wanted.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
}

VkCompositeAlphaFlagBitsKHR chooseCompositeAlpha(VkCompositeAlphaFlagsKHR supported) {
  for (auto a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                 VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
    if (supported & a) return a;
  throw Error("the window surface supports no composite alpha mode");
}

Swapchain::Status presentStatus(VkResult r, const char* call) {
  switch (r) {
    case VK_SUCCESS: return Swapchain::Status::Ok;
    case VK_SUBOPTIMAL_KHR: return Swapchain::Status::Suboptimal;
    case VK_ERROR_OUT_OF_DATE_KHR: return Swapchain::Status::OutOfDate;
    default: throwVkError(r, call, __FILE__, __LINE__);
  }
}

}  // namespace

std::vector<std::string> swapchainDeviceExtensions() { return {VK_KHR_SWAPCHAIN_EXTENSION_NAME}; }

Surface::~Surface() {
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
}

void requirePresentSupport(const Context& ctx, VkSurfaceKHR surface) {
  VkBool32 supported = VK_FALSE;
  VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface, &supported));
  if (!supported)
    throw Error("queue family " + std::to_string(ctx.queueFamily()) + " of " + ctx.deviceName() +
                " cannot present to this window (vkGetPhysicalDeviceSurfaceSupportKHR); try another --device");
}

Swapchain::Swapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D extent) : ctx_(ctx), surface_(surface) {
  create(extent, VK_NULL_HANDLE);
}

void Swapchain::recreate(VkExtent2D extent) {
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));  // nothing may still use the old images or semaphores
  UniqueSwapchain old = std::move(swapchain_);
  try {
    create(extent, old);
  } catch (...) {
    // Keep the old one: a retired swapchain still presents what it acquired, and its next acquire
    // reports out of date, so the caller tries again.
    if (!swapchain_) swapchain_ = std::move(old);
    throw;
  }
}

void Swapchain::create(VkExtent2D wanted, VkSwapchainKHR old) {
  VkPhysicalDevice pd = ctx_.physicalDevice();
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(pd, surface_, &caps));
  if ((caps.supportedUsageFlags & kUsage) != kUsage)
    throw Error("the window surface does not support transfer usage of swapchain images");
  const VkSurfaceFormatKHR format = chooseFormat(pd, surface_);
  const VkExtent2D extent = chooseExtent(caps, wanted);
  if (extent.width == 0 || extent.height == 0) throw Error("cannot create a swapchain for a window of size 0 x 0");
  uint32_t images = caps.minImageCount + 1;
  if (caps.maxImageCount) images = std::min(images, caps.maxImageCount);

  VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sci.surface = surface_;
  sci.minImageCount = images;
  sci.imageFormat = format.format;
  sci.imageColorSpace = format.colorSpace;
  sci.imageExtent = extent;
  sci.imageArrayLayers = 1;
  sci.imageUsage = kUsage;
  sci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sci.preTransform = caps.currentTransform;
  sci.compositeAlpha = chooseCompositeAlpha(caps.supportedCompositeAlpha);
  sci.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always supported
  sci.clipped = VK_TRUE;
  sci.oldSwapchain = old;
  VkSwapchainKHR raw;
  VK_CHECK(vkCreateSwapchainKHR(ctx_.device(), &sci, nullptr, &raw));
  swapchain_ = UniqueSwapchain(ctx_.device(), raw);
  format_ = format.format;
  extent_ = extent;

  uint32_t count = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), raw, &count, nullptr));
  images_.resize(count);
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), raw, &count, images_.data()));
  renderDone_.clear();
  for (uint32_t i = 0; i < count; ++i) renderDone_.push_back(createSemaphore(ctx_));
}

Swapchain::Status Swapchain::acquire(VkSemaphore signal, uint32_t* index) {
  return presentStatus(vkAcquireNextImageKHR(ctx_.device(), swapchain_, UINT64_MAX, signal, VK_NULL_HANDLE, index),
                       "vkAcquireNextImageKHR");
}

Swapchain::Status Swapchain::present(uint32_t index) {
  VkSemaphore wait = renderDone_.at(index);
  VkSwapchainKHR swapchain = swapchain_;
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &wait;
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain;
  pi.pImageIndices = &index;
  return presentStatus(vkQueuePresentKHR(ctx_.queue(), &pi), "vkQueuePresentKHR");
}

}  // namespace prism
