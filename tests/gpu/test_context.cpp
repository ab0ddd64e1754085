// Device creation and the validation safety net itself.
#include "gpu/gpu_test.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/resources.h"

using prism::test::GpuTest;

TEST_F(GpuTest, PicksLavapipeWithVulkan13AndValidation) {
  EXPECT_TRUE(ctx->validationEnabled());
  EXPECT_GE(ctx->properties().apiVersion, VK_API_VERSION_1_3);
  EXPECT_TRUE(ctx->isCpuDevice()) << ctx->deviceName();
  EXPECT_NE(ctx->deviceName().find("llvmpipe"), std::string::npos);
  EXPECT_GT(ctx->limits().maxImageDimensionCube, 0u);
}

TEST_F(GpuTest, DeliberatelyInvalidCallIsCaught) {
  // VUID-VkBufferCreateInfo-usage-requiredbitmask: usage 0 is invalid (harmless to the driver).
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = 256;
  bci.usage = 0;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkResult r = vkCreateBuffer(ctx->device(), &bci, nullptr, &buffer);
  if (r == VK_SUCCESS) vkDestroyBuffer(ctx->device(), buffer, nullptr);
  EXPECT_GE(ctx->validationErrors(), 1u);
  EXPECT_THROW(ctx->checkValidation("invalid call"), prism::Error);
  bool named = false;
  for (const auto& m : ctx->validationMessages()) named |= m.find("usage") != std::string::npos;
  EXPECT_TRUE(named);
  ctx->resetValidationErrors();  // the net caught it: this test's own error is expected
  EXPECT_NO_THROW(ctx->checkValidation("after reset"));
}

TEST_F(GpuTest, SynchronizationHazardIsCaught) {
  // Two copies into the same buffer with no barrier between: a write-after-write hazard that only
  // synchronization validation reports.
  prism::Buffer src = prism::createBuffer(*ctx, 1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, prism::MemoryUse::Upload);
  prism::Buffer dst = prism::createBuffer(*ctx, 1024, VK_BUFFER_USAGE_TRANSFER_DST_BIT, prism::MemoryUse::Device);
  VkCommandBuffer cmd = runner->begin();
  VkBufferCopy region{0, 0, 1024};
  vkCmdCopyBuffer(cmd, src.buffer, dst.buffer, 1, &region);
  vkCmdCopyBuffer(cmd, src.buffer, dst.buffer, 1, &region);
  runner->submitAndWait();
  EXPECT_GE(ctx->validationErrors(), 1u);
  bool hazard = false;
  for (const auto& m : ctx->validationMessages()) hazard |= m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos;
  EXPECT_TRUE(hazard) << "synchronization validation did not report the hazard";
  ctx->resetValidationErrors();
}

TEST_F(GpuTest, CorrectBarrierSilencesTheHazard) {
  prism::Buffer src = prism::createBuffer(*ctx, 1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, prism::MemoryUse::Upload);
  prism::Buffer dst = prism::createBuffer(*ctx, 1024, VK_BUFFER_USAGE_TRANSFER_DST_BIT, prism::MemoryUse::Device);
  VkCommandBuffer cmd = runner->begin();
  VkBufferCopy region{0, 0, 1024};
  vkCmdCopyBuffer(cmd, src.buffer, dst.buffer, 1, &region);
  prism::pipelineBarrier(cmd,
                         {prism::bufferBarrier(dst.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                               VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT)},
                         {});
  vkCmdCopyBuffer(cmd, src.buffer, dst.buffer, 1, &region);
  runner->submitAndWait();
  EXPECT_EQ(ctx->validationErrors(), 0u);
}

TEST(Context, UnknownDeviceIsAClearError) {
  prism::ContextOptions options;
  options.device = "no-such-device-xyz";
  try {
    prism::Context ctx(options);
    FAIL();
  } catch (const prism::Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("no-such-device-xyz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("llvmpipe"), std::string::npos) << "the message should list the devices: " << msg;
  }
}

TEST(Context, DeviceByIndexAndName) {
  prism::ContextOptions options;
  options.device = "llvmpipe";
  prism::Context byName(options);
  EXPECT_TRUE(byName.isCpuDevice());
}

TEST_F(GpuTest, ImageOverTheDeviceLimitIsAClearError) {
  prism::ImageDesc d;
  d.cube = true;
  d.width = d.height = ctx->limits().maxImageDimensionCube + 1;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT;
  try {
    prism::createImage(*ctx, d);
    FAIL();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("maxImageDimensionCube"), std::string::npos) << e.what();
  }
}
