// A Vulkan device as vkvol sees it (Engine::list_devices, Engine::device).
#pragma once

#include <cstdint>
#include <string>

namespace vkvol {

struct DeviceInfo {
  int index = 0;
  std::string name;
  std::string type;       // "discrete", "integrated", "virtual", "cpu", "other"
  std::string api_version;
  std::string driver;
  std::uint64_t device_local_bytes = 0;
  std::uint32_t max_image_dimension_3d = 0;
  std::uint32_t max_image_array_layers = 0;  // the axis-aligned slice stacks are 2D arrays
};

}  // namespace vkvol
