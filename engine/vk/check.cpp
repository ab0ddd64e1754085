#include "vk/check.h"

#include <filesystem>

namespace prism {

const char* vkResultName(VkResult result) {
  switch (result) {
#define PRISM_CASE(x) case x: return #x;
    PRISM_CASE(VK_SUCCESS)
    PRISM_CASE(VK_NOT_READY)
    PRISM_CASE(VK_TIMEOUT)
    PRISM_CASE(VK_INCOMPLETE)
    PRISM_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    PRISM_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    PRISM_CASE(VK_ERROR_INITIALIZATION_FAILED)
    PRISM_CASE(VK_ERROR_DEVICE_LOST)
    PRISM_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    PRISM_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    PRISM_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    PRISM_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    PRISM_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    PRISM_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    PRISM_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    PRISM_CASE(VK_ERROR_FRAGMENTED_POOL)
    PRISM_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    PRISM_CASE(VK_ERROR_SURFACE_LOST_KHR)
    PRISM_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    PRISM_CASE(VK_SUBOPTIMAL_KHR)
    PRISM_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef PRISM_CASE
    default: return "VkResult(unknown)";
  }
}

void throwVkError(VkResult result, const char* call, const char* file, int line) {
  std::string msg = std::string(call) + " failed with " + vkResultName(result) + " (" +
                    std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")";
  if (result == VK_ERROR_DEVICE_LOST) msg = "Vulkan device lost: " + msg;
  throw Error(msg);
}

}  // namespace prism
