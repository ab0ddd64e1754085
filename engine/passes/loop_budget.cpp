#include "passes/loop_budget.h"

#include <cstring>

#include <glm/glm.hpp>

#include "shared.h"

namespace prism {

namespace {
constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kTransfer = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
constexpr VkAccessFlags2 kAdds = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
}  // namespace

LoopBudgetCount::LoopBudgetCount(const Context& ctx)
    : ctx_(ctx),
      buffer_(createBuffer(ctx, sizeof(glm::uvec4),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           MemoryUse::Upload)) {
  std::memset(buffer_.mapped, 0, sizeof(glm::uvec4));
}

Bind LoopBudgetCount::bind() const { return Bind::buf(PRISM_BIND_LOOP_BUDGET, buffer_.buffer); }

VkBufferMemoryBarrier2 LoopBudgetCount::between() const { return bufferBarrier(buffer_.buffer, kCompute, kAdds, kCompute, kAdds); }

void LoopBudgetCount::recordReset(VkCommandBuffer cmd) const {
  pipelineBarrier(cmd, {bufferBarrier(buffer_.buffer, kCompute | kTransfer, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT)}, {});
  vkCmdFillBuffer(cmd, buffer_.buffer, 0, sizeof(glm::uvec4), 0u);
  pipelineBarrier(cmd, {bufferBarrier(buffer_.buffer, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT, kCompute, kAdds)}, {});
}

uint32_t LoopBudgetCount::read(CommandRunner& runner) const {
  const std::vector<std::byte> bytes =
      readbackBuffer(ctx_, runner, buffer_.buffer, sizeof(glm::uvec4), kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  glm::uvec4 v;
  std::memcpy(&v, bytes.data(), sizeof v);
  return v.x;
}

}  // namespace prism
