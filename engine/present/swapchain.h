// Presentation to a window surface: the surface's ownership, the present-support check and the
// swapchain (acquire, present, recreate). Knows nothing about windows: the app creates the
// surface (e.g. with GLFW) and hands it over. Needs a Context created with the surface's instance
// extensions and VK_KHR_swapchain (swapchainDeviceExtensions()).
#pragma once
#include <string>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace prism {

// The device extensions presentation needs (for ContextOptions::deviceExtensions).
std::vector<std::string> swapchainDeviceExtensions();

// Owns a VkSurfaceKHR (destroyed with its instance's vkDestroySurfaceKHR; must go before the Context).
class Surface {
 public:
  Surface(VkInstance instance, VkSurfaceKHR surface) : instance_(instance), surface_(surface) {}
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  VkSurfaceKHR get() const { return surface_; }

 private:
  VkInstance instance_;
  VkSurfaceKHR surface_;
};

// Throws prism::Error unless the context's queue family can present to `surface`.
void requirePresentSupport(const Context& ctx, VkSurfaceKHR surface);

using UniqueSwapchain = Unique<VkSwapchainKHR, vkDestroySwapchainKHR>;

class Swapchain {
 public:
  // `extent` is the window's framebuffer size (used when the surface leaves the size to the
  // swapchain). Images are TRANSFER_DST (the frame is copied in) and TRANSFER_SRC (screenshots).
  Swapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D extent);

  // Waits for the device to go idle, then replaces the swapchain (passing the old one on).
  void recreate(VkExtent2D extent);

  enum class Status { Ok, Suboptimal, OutOfDate };
  // Next image; `signal` is signalled when it may be written. OutOfDate: nothing was acquired.
  Status acquire(VkSemaphore signal, uint32_t* index);
  // Presents image `index` once its renderDone(index) semaphore is signalled.
  Status present(uint32_t index);

  VkFormat format() const { return format_; }
  VkExtent2D extent() const { return extent_; }
  uint32_t imageCount() const { return uint32_t(images_.size()); }
  VkImage image(uint32_t index) const { return images_.at(index); }
  // Signalled by the frame's submission, waited for by its presentation (one per image).
  VkSemaphore renderDone(uint32_t index) const { return renderDone_.at(index); }

 private:
  void create(VkExtent2D extent, VkSwapchainKHR old);

  const Context& ctx_;
  VkSurfaceKHR surface_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{};
  UniqueSwapchain swapchain_;
  std::vector<VkImage> images_;  // owned by the swapchain
  std::vector<UniqueSemaphore> renderDone_;
};

}  // namespace prism
