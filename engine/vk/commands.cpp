#include "vk/commands.h"

#include "vk/check.h"

namespace prism {

void beginColorDepthRendering(VkCommandBuffer cmd, VkImageView color, VkAttachmentLoadOp colorLoad, VkImageView depth, float depthClear,
                              uint32_t width, uint32_t height) {
  const VkRenderingAttachmentInfo colorInfo{.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                            .imageView = color,
                                            .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                            .loadOp = colorLoad,
                                            .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
  VkClearValue clear{};
  clear.depthStencil = {depthClear, 0};
  const VkRenderingAttachmentInfo depthInfo{.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                            .imageView = depth,
                                            .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                            .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                            .storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                            .clearValue = clear};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {width, height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &colorInfo;
  ri.pDepthAttachment = &depthInfo;
  vkCmdBeginRendering(cmd, &ri);
  const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {width, height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

UniqueCommandPool createCommandPool(const Context& ctx) {
  VkCommandPoolCreateInfo cpci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  cpci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  cpci.queueFamilyIndex = ctx.queueFamily();
  VkCommandPool pool;
  VK_CHECK(vkCreateCommandPool(ctx.device(), &cpci, nullptr, &pool));
  return UniqueCommandPool(ctx.device(), pool);
}

VkCommandBuffer allocateCommandBuffer(const Context& ctx, VkCommandPool pool) {
  VkCommandBufferAllocateInfo cbai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cbai.commandPool = pool;
  cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cbai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &cbai, &cmd));
  return cmd;
}

UniqueFence createFence(const Context& ctx, bool signaled) {
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  if (signaled) fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence fence;
  VK_CHECK(vkCreateFence(ctx.device(), &fci, nullptr, &fence));
  return UniqueFence(ctx.device(), fence);
}

UniqueSemaphore createSemaphore(const Context& ctx) {
  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore sem;
  VK_CHECK(vkCreateSemaphore(ctx.device(), &sci, nullptr, &sem));
  return UniqueSemaphore(ctx.device(), sem);
}

CommandRunner::CommandRunner(const Context& ctx)
    : ctx_(ctx), pool_(createCommandPool(ctx)), cmd_(allocateCommandBuffer(ctx, pool_)), fence_(createFence(ctx, false)) {}

VkCommandBuffer CommandRunner::begin() {
  if (recording_) throw Error("CommandRunner::begin called twice");
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  recording_ = true;
  return cmd_;
}

void CommandRunner::submitAndWait() {
  if (!recording_) throw Error("CommandRunner::submitAndWait without begin");
  recording_ = false;
  VK_CHECK(vkEndCommandBuffer(cmd_));
  VkCommandBufferSubmitInfo cbsi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbsi.commandBuffer = cmd_;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbsi;
  VkFence fence = fence_;
  VK_CHECK(vkResetFences(ctx_.device(), 1, &fence));
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, fence));
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
}

TimestampQueries::TimestampQueries(const Context& ctx, uint32_t count)
    : ctx_(ctx), count_(count), periodNs_(ctx.limits().timestampPeriod) {
  uint32_t bits = 64;
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice(), &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice(), &n, families.data());
  bits = families.at(ctx.queueFamily()).timestampValidBits;
  mask_ = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
  VkQueryPoolCreateInfo qpci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  qpci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  qpci.queryCount = count;
  VkQueryPool pool;
  VK_CHECK(vkCreateQueryPool(ctx.device(), &qpci, nullptr, &pool));
  pool_ = UniqueQueryPool(ctx.device(), pool);
  reset();
}

void TimestampQueries::reset() { vkResetQueryPool(ctx_.device(), pool_, 0, count_); }

void TimestampQueries::write(VkCommandBuffer cmd, VkPipelineStageFlags2 stage, uint32_t index) {
  if (index >= count_) throw Error("timestamp query index out of range");
  vkCmdWriteTimestamp2(cmd, stage, pool_, index);
}

void TimestampQueries::read(std::span<uint64_t> out) {
  if (out.empty()) return;
  if (out.size() > count_) throw Error("timestamp read-back larger than the pool");
  VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, uint32_t(out.size()), out.size_bytes(), out.data(),
                                 sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (auto& v : out) v &= mask_;
}

}  // namespace prism
