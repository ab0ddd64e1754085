// A compute dispatch whose output is read back and checked exactly.
#include <cstring>

#include "gpu/gpu_test.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

using prism::test::GpuTest;

TEST_F(GpuTest, ComputeDispatchIsExact) {
  const uint32_t count = 100003;  // not a multiple of the workgroup: the tail is guarded
  prism::Program program = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_fill.comp"),
                                                       sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  prism::Buffer out = prism::createBuffer(*ctx, (count + 64) * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                          prism::MemoryUse::Readback);
  std::memset(out.mapped, 0xAB, out.size);
  VkCommandBuffer cmd = runner->begin();
  prism::bindProgram(*ctx, cmd, program, {prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
  prism::pushConstants(cmd, program, glm::uvec4(count, 3u, 7u, 0u));
  vkCmdDispatch(cmd, prism::groupCount(count, PRISM_TEST_GROUP), 1, 1);
  prism::pipelineBarrier(cmd,
                         {prism::bufferBarrier(out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                               VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                                               VK_ACCESS_2_HOST_READ_BIT)},
                         {});
  runner->submitAndWait();
  const auto* v = static_cast<const uint32_t*>(out.mapped);
  for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(v[i], i * 3u + 7u) << i;
  EXPECT_EQ(v[count], 0xABABABABu);  // nothing written past the end
}

TEST_F(GpuTest, WorkgroupSizeMismatchIsRefused) {
  EXPECT_THROW(prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_fill.comp"), sizeof(glm::uvec4), {32, 1, 1}),
               prism::Error);
  EXPECT_THROW(prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_fill.comp"), 32, {PRISM_TEST_GROUP, 1, 1}),
               prism::Error);
}

TEST_F(GpuTest, MissingBindingIsRefused) {
  prism::Program program = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_fill.comp"),
                                                       sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  VkCommandBuffer cmd = runner->begin();
  EXPECT_THROW(prism::bindProgram(*ctx, cmd, program, {}), prism::Error);
  runner->submitAndWait();
}

TEST_F(GpuTest, GpuTimestampsAdvance) {
  prism::TimestampQueries queries(*ctx, 2);
  VkCommandBuffer cmd = runner->begin();
  queries.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 0);
  queries.write(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, 1);
  runner->submitAndWait();
  std::vector<uint64_t> t(2);
  queries.read(t);
  EXPECT_GE(t[1], t[0]);
  EXPECT_GT(t[0], 0u);
}

namespace {

// One workgroup of test kernel `name` (its local size `localSize`, specialization `constants`,
// push constants `push`): the first `words` uints of its output buffer at `binding`.
std::vector<uint32_t> runKernel(const prism::Context& ctx, prism::CommandRunner& runner, const char* name, uint32_t localSize,
                                const std::vector<uint32_t>& constants, uint32_t binding, glm::uvec4 push, uint32_t words) {
  prism::Program program =
      prism::createComputeProgram(ctx, prism::test::loadTestShader(ctx, name), sizeof(glm::uvec4), {localSize, 1, 1}, constants);
  prism::Buffer out = prism::createBuffer(ctx, words * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Readback);
  std::memset(out.mapped, 0, out.size);
  VkCommandBuffer cmd = runner.begin();
  prism::bindProgram(ctx, cmd, program, {prism::Bind::buf(binding, out.buffer)});
  prism::pushConstants(cmd, program, push);
  vkCmdDispatch(cmd, 1, 1, 1);
  prism::pipelineBarrier(cmd,
                         {prism::bufferBarrier(out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                               VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                                               VK_ACCESS_2_HOST_READ_BIT)},
                         {});
  runner.submitAndWait();
  const auto* v = static_cast<const uint32_t*>(out.mapped);
  return {v, v + words};
}

// test_spec.comp's seven values under `constants` (constant_id i takes constants[i]).
std::vector<uint32_t> specValues(const prism::Context& ctx, prism::CommandRunner& runner, const std::vector<uint32_t>& constants) {
  return runKernel(ctx, runner, "test_spec.comp", 1, constants, PRISM_BIND_TARGET, glm::uvec4(100u, 0u, 0u, 0u), 7);
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

}  // namespace

TEST_F(GpuTest, SpecializationConstantsTakeTheirValuesBeforeTheDriverAsThroughIt) {
  // Defaults (no constants), some given, all given (a float, a negative int, a bool, an array's
  // size): the values the shader computes, specialized by SPIRV-Tools and by the driver alike.
  struct Case {
    std::vector<uint32_t> constants;
    std::vector<uint32_t> expected;
  };
  const Case cases[] = {
      {{}, {7u, uint32_t(-3), bits(0.75f), 22u, 2u, 101u, 0xF00Du}},
      {{5u}, {5u, uint32_t(-3), bits(0.75f), 16u, 2u, 101u, 0xF00Du}},
      {{9u, uint32_t(-40), bits(1.5f), 1u, 5u}, {9u, uint32_t(-40), bits(4.5f), 28u, 5u, 116u, 0xB001u}},
  };
  const bool before = prism::specializesBeforeDriver();
  for (bool beforeDriver : {true, false}) {
    prism::setSpecializeBeforeDriver(beforeDriver);
    for (const Case& c : cases) EXPECT_EQ(specValues(*ctx, *runner, c.constants), c.expected) << "before the driver: " << beforeDriver;
  }
  prism::setSpecializeBeforeDriver(before);
}

namespace {

// test_loop_budget.comp's eight lanes: (first loop's count, second loop's count, the check's flag) each.
std::vector<uint32_t> loopBudget(const prism::Context& ctx, prism::CommandRunner& runner, uint32_t first, uint32_t second) {
  return runKernel(ctx, runner, "test_loop_budget.comp", 8, {}, 0, glm::uvec4(first, second, 2u, 0u), 24);
}

}  // namespace

TEST_F(GpuTest, ALoopBudgetCheckSeesTheBudgetSpent) {
  // Within the budget every loop runs to its end and the check (loop_budget.glsl) sees nothing. On
  // lavapipe one lane's 70 000 iterations spend the budget of its whole SIMD block: the loop that
  // follows ends after one iteration in every lane, and the check sees it. (A device without such a
  // budget runs every loop to its end and the check stays quiet: asserted there too.)
  const std::vector<uint32_t> within = loopBudget(*ctx, *runner, 60000, 100);
  for (uint32_t lane = 0; lane < 8; ++lane) {
    EXPECT_EQ(within[3 * lane], lane == 0 ? 60000u : 0u) << "lane " << lane;
    EXPECT_EQ(within[3 * lane + 1], 100u) << "lane " << lane;
    EXPECT_EQ(within[3 * lane + 2], 0u) << "lane " << lane;
  }
  const std::vector<uint32_t> past = loopBudget(*ctx, *runner, 70000, 100);
  const bool budget = past[0] < 70000u;
  if (ctx->isCpuDevice()) {
    EXPECT_TRUE(budget) << "lavapipe ran 70 000 iterations of one loop: the budget this check is for is gone";
    EXPECT_EQ(past[0], 65535u);
  }
  for (uint32_t lane = 0; lane < 8; ++lane) {
    EXPECT_EQ(past[3 * lane + 1], budget ? 1u : 100u) << "lane " << lane;
    EXPECT_EQ(past[3 * lane + 2], budget ? 1u : 0u) << "lane " << lane;
  }
}
