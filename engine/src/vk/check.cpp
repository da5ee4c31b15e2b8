#include "vk/check.h"

namespace vkvol::vk {

const char* result_name(VkResult result) {
  switch (result) {
#define VKVOL_CASE(r) case r: return #r;
    VKVOL_CASE(VK_SUCCESS)
    VKVOL_CASE(VK_NOT_READY)
    VKVOL_CASE(VK_TIMEOUT)
    VKVOL_CASE(VK_INCOMPLETE)
    VKVOL_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    VKVOL_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    VKVOL_CASE(VK_ERROR_INITIALIZATION_FAILED)
    VKVOL_CASE(VK_ERROR_DEVICE_LOST)
    VKVOL_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    VKVOL_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    VKVOL_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    VKVOL_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    VKVOL_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    VKVOL_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    VKVOL_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    VKVOL_CASE(VK_ERROR_FRAGMENTED_POOL)
    VKVOL_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    VKVOL_CASE(VK_ERROR_UNKNOWN)
#undef VKVOL_CASE
    default: return "VkResult(unknown)";
  }
}

Error vulkan_error(VkResult result, const char* call) {
  const bool oom = result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY;
  Error e{oom ? ErrorCode::DeviceLimit : ErrorCode::Vulkan,
          std::string(call) + " failed: " + result_name(result), static_cast<int>(result)};
  return e;
}

}  // namespace vkvol::vk
