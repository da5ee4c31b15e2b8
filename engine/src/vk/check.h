// One way to check a VkResult: failures become a vkvol::Error naming the call.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "vkvol/result.h"

namespace vkvol::vk {

const char* result_name(VkResult result);
Error vulkan_error(VkResult result, const char* call);

}  // namespace vkvol::vk

// Evaluates a Vulkan call; on failure returns an Error (code Vulkan, or DeviceLimit for
// out-of-memory) that names the call and its VkResult. Never compiled out.
#define VKVOL_VK_CHECK(call)                                         \
  do {                                                               \
    const VkResult vkvol_vk_result_ = (call);                        \
    if (vkvol_vk_result_ != VK_SUCCESS)                              \
      return ::vkvol::vk::vulkan_error(vkvol_vk_result_, #call);     \
  } while (0)
