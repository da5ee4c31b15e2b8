// Device memory: one allocation per resource (vkvol holds a handful of large resources, so a
// sub-allocator would buy nothing). Allocations are tracked so renders can report memory use.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

#include "vk/context.h"
#include "vk/unique.h"
#include "vkvol/result.h"

namespace vkvol::vk {

class Memory {
 public:
  Memory() = default;
  // `what` names the resource in the error when the allocation fails.
  static Result<Memory> allocate(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags flags,
                                 const char* what);
  Memory(Memory&& o) noexcept;
  Memory& operator=(Memory&& o) noexcept;
  ~Memory();

  VkDeviceMemory get() const { return memory_.get(); }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }  // non-null for host-visible memory

 private:
  void release();
  Context* ctx_ = nullptr;
  Unique<VkDeviceMemory> memory_;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

}  // namespace vkvol::vk
