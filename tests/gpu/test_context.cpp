// Device creation and the validation safety net itself.
#include <string>
#include <vector>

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

namespace {

// The device names in the loader's order, from an instance of our own (what an index selects).
std::vector<std::string> deviceNames() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance instance = VK_NULL_HANDLE;
  if (vkCreateInstance(&ci, nullptr, &instance) != VK_SUCCESS) return {};
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  std::vector<std::string> names;
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    names.push_back(p.deviceName);
  }
  vkDestroyInstance(instance, nullptr);
  return names;
}

}  // namespace

TEST(Context, DeviceByIndexAndName) {
  const std::vector<std::string> names = deviceNames();
  ASSERT_FALSE(names.empty()) << "no Vulkan device to select";
  // By index: every usable index gives the device the loader lists there (lavapipe at least).
  bool lavapipeByIndex = false;
  for (size_t i = 0; i < names.size(); ++i) {
    prism::ContextOptions options;
    options.device = std::to_string(i);
    try {
      prism::Context byIndex(options);
      EXPECT_EQ(byIndex.deviceName(), names[i]) << "index " << i;
      lavapipeByIndex = lavapipeByIndex || byIndex.isCpuDevice();
    } catch (const prism::Error& e) {
      // A device prism cannot use (missing features) is listed as such; anything else is a bug.
      if (std::string(e.what()).find("[" + std::to_string(i) + "] " + names[i] + " (unusable") == std::string::npos)
        ADD_FAILURE() << "index " << i << " (" << names[i] << "): " << e.what();
    }
  }
  EXPECT_TRUE(lavapipeByIndex) << "lavapipe was not selected by its index";
  // One past the last index selects nothing, with a message naming what was asked for.
  prism::ContextOptions past;
  past.device = std::to_string(names.size());
  try {
    prism::Context none(past);
    ADD_FAILURE() << "index " << names.size() << " selected " << none.deviceName();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + past.device + "'"), std::string::npos) << e.what();
  }
  // By part of the name.
  prism::ContextOptions options;
  options.device = "llvmpipe";
  prism::Context byName(options);
  EXPECT_TRUE(byName.isCpuDevice());
  EXPECT_NE(byName.deviceName().find("llvmpipe"), std::string::npos) << byName.deviceName();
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
