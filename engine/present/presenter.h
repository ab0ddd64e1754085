// Shows a rendered frame in a window: copies (or blits, when the formats or sizes differ) a 2D
// colour image into the next swapchain image and presents it. One frame in flight: an acquire
// semaphore, one command buffer and a fence; the swapchain's per-image semaphores gate present.
#pragma once
#include "base/host_image.h"
#include "present/swapchain.h"
#include "vk/barriers.h"
#include "vk/resources.h"

namespace prism {

class Presenter {
 public:
  Presenter(const Context& ctx, VkSurfaceKHR surface, VkExtent2D extent);
  ~Presenter();  // waits for the last submission
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // `source` (an RGBA8 2D image, in `state`, returned to `state` afterwards) into the next
  // swapchain image, then presents it. OutOfDate: nothing was presented; Suboptimal: presented,
  // but the swapchain no longer matches the surface. Either way, recreate() before the next.
  // `capture`: also reads back the image as presented (RGBA, whatever the swapchain's channel
  // order); waits for the GPU.
  Swapchain::Status present(const Image& source, ImageState state, ImageData* capture = nullptr);

  // After OutOfDate/Suboptimal or a resize; `extent` is the window's framebuffer size (not 0 x 0).
  void recreate(VkExtent2D extent);
  const Swapchain& swapchain() const { return swapchain_; }
  void wait();  // until the last submission has finished

 private:
  void record(const Image& source, ImageState state, uint32_t index, const Buffer* readback);
  void submit(uint32_t index);
  ImageData readCapture(const Buffer& readback) const;

  const Context& ctx_;
  Swapchain swapchain_;
  UniqueCommandPool pool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  UniqueSemaphore acquired_;
  UniqueFence done_;  // created signalled: the first wait returns at once
};

}  // namespace prism
