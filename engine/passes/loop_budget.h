// A pass's count of shader invocations that ran out of the device's loop budget
// (shaders/loop_budget.glsl: lavapipe ends all of an invocation's loops after 65 535 iterations in
// all, leaving its results wrong). The shader adds to it at PRISM_BIND_LOOP_BUDGET (a uvec4, x the
// count); the pass reads it back after its work ran.
#pragma once
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"
#include "vk/transfer.h"

namespace prism {

class LoopBudgetCount {
 public:
  explicit LoopBudgetCount(const Context& ctx);  // at 0
  Bind bind() const;
  // Between two dispatches that add to it (atomics): the later after the earlier.
  VkBufferMemoryBarrier2 between() const;
  // Records setting it back to 0, after earlier dispatches' adds and reads.
  void recordReset(VkCommandBuffer cmd) const;
  // The count, once what added to it has run.
  uint32_t read(CommandRunner& runner) const;

 private:
  const Context& ctx_;
  Buffer buffer_;
};

}  // namespace prism
