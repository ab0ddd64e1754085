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
