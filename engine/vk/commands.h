// Command recording and submission, and GPU timestamp queries.
#pragma once
#include <span>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace prism {

// A resettable command pool on the context's queue family, and one primary command buffer from it
// (freed with the pool).
UniqueCommandPool createCommandPool(const Context& ctx);
VkCommandBuffer allocateCommandBuffer(const Context& ctx, VkCommandPool pool);
UniqueFence createFence(const Context& ctx, bool signaled);
UniqueSemaphore createSemaphore(const Context& ctx);

// Begins dynamic rendering over the whole width x height of one colour attachment (loaded by
// `colorLoad`, stored) and a depth attachment cleared to `depthClear` (not stored), both in their
// attachment-optimal layouts, and sets that area as the viewport (depth 0..1) and the scissor.
void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView color, VkAttachmentLoadOp colorLoad, VkImageView depth, float depthClear,
                              uint32_t width, uint32_t height);

// A command pool with one reusable primary command buffer and a fence: begin(), record,
// submitAndWait(). Used for uploads, read-backs and (in fenced timing) for one pass at a time.
class CommandRunner {
 public:
  explicit CommandRunner(const Context& ctx);
  VkCommandBuffer begin();
  void submitAndWait();

 private:
  const Context& ctx_;
  UniqueCommandPool pool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  UniqueFence fence_;
  bool recording_ = false;
};

// A pool of timestamp queries, reset from the host before each use.
class TimestampQueries {
 public:
  TimestampQueries(const Context& ctx, uint32_t count);
  void reset();  // host reset of all queries (call when the GPU no longer uses them)
  void write(VkCommandBuffer cmd, VkPipelineStageFlags2 stage, uint32_t index);
  // Reads the first out.size() queries (raw ticks, masked to the valid bits); waits for them.
  void read(std::span<uint64_t> out);
  double ticksToMs(uint64_t ticks) const { return double(ticks) * periodNs_ * 1e-6; }
  uint32_t capacity() const { return count_; }

 private:
  const Context& ctx_;
  UniqueQueryPool pool_;
  uint32_t count_;
  double periodNs_;
  uint64_t mask_;
};

}  // namespace prism
