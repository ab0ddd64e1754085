// Instance, physical device choice, logical device and queue, and the validation safety net.
#pragma once
#include <atomic>
#include <mutex>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

namespace prism {

struct ContextOptions {
  // Enable VK_LAYER_KHRONOS_validation with a messenger that counts errors.
  bool validation = false;
  // Also enable synchronization validation (needs `validation`).
  bool syncValidation = false;
  // Which device: "" reads PRISM_DEVICE, and if that is unset too picks lavapipe. Otherwise
  // "lavapipe", "gpu" (the first discrete or integrated GPU), a device index, or a substring of
  // the device name.
  std::string device;
  std::vector<std::string> instanceExtensions;  // e.g. what GLFW needs
  std::vector<std::string> deviceExtensions;    // e.g. VK_KHR_swapchain
};

class Context {
 public:
  explicit Context(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physicalDevice() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queueFamily() const { return queueFamily_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  // The device's default subgroup size (VkPhysicalDeviceSubgroupProperties): what a compute
  // shader's subgroups usually hold, not a promise (SPIR-V 1.6 lets it vary per pipeline).
  uint32_t subgroupSize() const { return subgroupSize_; }
  bool isCpuDevice() const { return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  std::string deviceName() const { return properties_.deviceName; }
  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

  // The safety net: validation errors reported since creation (or the last reset).
  bool validationEnabled() const { return validation_; }
  uint32_t validationErrors() const { return errorCount_.load(); }
  std::vector<std::string> validationMessages() const;
  void resetValidationErrors();
  // Throws prism::Error naming `where` and the first message when any validation error happened.
  void checkValidation(const char* where) const;

  PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr;

 private:
  static VkBool32 VKAPI_PTR debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                          VkDebugUtilsMessageTypeFlagsEXT types,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);
  void destroy();

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queueFamily_ = 0;
  VkPhysicalDeviceProperties properties_{};
  uint32_t subgroupSize_ = 0;
  VkPhysicalDeviceMemoryProperties memory_{};
  bool validation_ = false;
  std::atomic<uint32_t> errorCount_{0};
  mutable std::mutex messagesMutex_;
  std::vector<std::string> messages_;
};

}  // namespace prism
