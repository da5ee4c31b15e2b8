// The Vulkan instance, the chosen physical device, the logical device and its one queue.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vkvol/device.h"
#include "vkvol/result.h"

namespace vkvol::vk {

struct ContextOptions {
  std::string device;  // name substring or index; empty: $VKVOL_DEVICE, then by type
  bool validate = false;
  std::function<void(const std::string&)> on_validation_message;
};

class Context {
 public:
  static Result<std::unique_ptr<Context>> create(const ContextOptions& options);
  // A context on the application's objects, which it keeps owning (vkvol/vulkan_interop.h):
  // checks the device and queue family, destroys nothing of theirs.
  static Result<std::unique_ptr<Context>> adopt(VkInstance instance, VkPhysicalDevice physical_device,
                                                VkDevice device, VkQueue queue, std::uint32_t queue_family);
  // Lists devices without creating a logical device.
  static Result<std::vector<DeviceInfo>> enumerate_devices();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
  const DeviceInfo& info() const { return info_; }
  bool timestamps_supported() const { return timestamps_supported_; }

  // Memory type with all `required` flags among `type_bits`, or -1.
  int find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required) const;

  std::uint64_t validation_message_count() const { return messages_.load(); }
  // Device memory currently allocated through vkvol's wrappers.
  std::uint64_t allocated_bytes() const { return allocated_bytes_.load(); }
  void track_allocation(std::int64_t delta) { allocated_bytes_ += static_cast<std::uint64_t>(delta); }

 private:
  Context() = default;
  static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT types,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                       void* user);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_properties_{};
  DeviceInfo info_;
  bool timestamps_supported_ = false;
  bool adopted_ = false;  // the instance and device are the application's
  std::function<void(const std::string&)> on_message_;
  std::atomic<std::uint64_t> messages_{0};
  std::atomic<std::uint64_t> allocated_bytes_{0};
};

}  // namespace vkvol::vk
