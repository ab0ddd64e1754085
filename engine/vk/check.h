// Vulkan result checking. Every VkResult goes through VK_CHECK; a failure throws prism::Error
// (base/error.h) naming the call, the result and where it happened.
#pragma once
#include <string>
#include <vulkan/vulkan.h>

#include "base/error.h"

namespace prism {

const char* vkResultName(VkResult result);
[[noreturn]] void throwVkError(VkResult result, const char* call, const char* file, int line);

}  // namespace prism

#define VK_CHECK(call)                                                     \
  do {                                                                     \
    VkResult prism_vk_result_ = (call);                                    \
    if (prism_vk_result_ != VK_SUCCESS)                                    \
      ::prism::throwVkError(prism_vk_result_, #call, __FILE__, __LINE__);  \
  } while (0)
