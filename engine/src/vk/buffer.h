// A VkBuffer with its own memory.
#pragma once

#include <vulkan/vulkan.h>

#include "vk/memory.h"

namespace vkvol::vk {

enum class BufferKind {
  Staging,   // host-visible, coherent: uploads
  Readback,  // host-visible, cached if possible: downloads
  Dynamic,   // host-visible, coherent: per-frame vertex and uniform data
  Device,    // device-local
};

class Buffer {
 public:
  Buffer() = default;
  static Result<Buffer> create(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferKind kind,
                               const char* what);
  VkBuffer get() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return memory_.mapped(); }
  // Makes host writes visible to the device (or device writes to the host) on non-coherent memory.
  Result<void> flush(Context& ctx) const;
  Result<void> invalidate(Context& ctx) const;

  // Host data for a Dynamic buffer that may have to grow: (re)creates `buffer` when it is smaller
  // than `bytes` (with headroom, so a slowly growing slice count does not reallocate every frame),
  // then copies and flushes. Only valid while no submitted work reads the buffer.
  static Result<void> write_dynamic(Context& ctx, Buffer& buffer, const void* data, VkDeviceSize bytes,
                                    VkBufferUsageFlags usage, const char* what);

 private:
  Unique<VkBuffer> buffer_;
  Memory memory_;
  VkDeviceSize size_ = 0;
  bool coherent_ = true;
};

}  // namespace vkvol::vk
